// skeletonlab-bench: load driver for a real skeletonlab-server process.
//
// Prints, as a table and as one JSON object (last line of stdout):
//   - p50/p99 latency of a one-node move on a 10 000-node document, next to a
//     bare gRPC echo of the same request and response in the same run (the echo
//     service lives in this driver), and their ratio (target <= 1.3), and of a
//     read that touches no store (the server's floor for a unary call);
//   - the same move on a 1 000 000-node document, and the 1M/10k ratio (<= 1.5);
//   - a client that is not ours: the same edit and a grpc.health.v1 Check,
//     alternated on one channel through the generic stub (raw bytes), and the
//     edit's cost over the health check (target <= 40 us at p50);
//   - edits per second from 8 concurrent clients on one document, and on 8
//     documents (one each: their commits share store transactions);
//   - p50/p99 delivery latency of a change to 32 watchers (target p99 < 5 ms);
//   - with --store: a second instance on the same database, the move and the
//     throughput through it (every call forwarded to the holder), and the
//     time from kill -9 of the holder to the first edit the second instance
//     accepts (it takes the document over when the lease expires).
// It is a benchmark, not a test: it asserts nothing.
//
//   skeletonlab-bench [--server-binary PATH] [--edits N] [--big-nodes N] [--sync normal|full]
//                     [--store URI]   (a PostgreSQL store; default: SQLite in a temporary folder)
//                     [--lease-seconds S]  (with --store; default 5)
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "echo.grpc.pb.h"
#include "skeletonlab/v1/collaboration.grpc.pb.h"
#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/editing.grpc.pb.h"
#include "testing/free_port.h"

namespace v1 = skeletonlab::v1;
using Clock = std::chrono::steady_clock;
using skeletonlab::testing::FreePort;

namespace {

struct Stats {
  double p50 = 0, p99 = 0, mean = 0;
};

Stats Summarize(std::vector<double> us) {
  Stats s;
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  s.p50 = us[us.size() / 2];
  s.p99 = us[std::min(us.size() - 1, static_cast<std::size_t>(us.size() * 0.99))];
  double sum = 0;
  for (double v : us) sum += v;
  s.mean = sum / us.size();
  return s;
}

v1::ApplyCommandsRequest MoveRequest(const std::string& doc, std::uint64_t node, double dx) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  auto* m = req.add_commands()->mutable_move();
  m->add_nodes(node);
  m->mutable_translation()->set_x(dx);
  return req;
}

class EchoImpl final : public skeletonlab::bench::Echo::CallbackService {
 public:
  explicit EchoImpl(v1::ApplyCommandsResponse typical) : typical_(std::move(typical)) {}
  grpc::ServerUnaryReactor* Echo(grpc::CallbackServerContext* ctx,
                                 const v1::ApplyCommandsRequest* req,
                                 v1::ApplyCommandsResponse* resp) override {
    *resp = typical_;  // a reply of the same size as the server's
    resp->set_revision(req->commands_size());
    auto* r = ctx->DefaultReactor();
    r->Finish(grpc::Status::OK);
    return r;
  }

 private:
  v1::ApplyCommandsResponse typical_;
};

std::string CreateChain(v1::DocumentService::Stub* docs, int n) {
  v1::CreateDocumentRequest req;
  req.set_name("bench-" + std::to_string(n));
  v1::Skeleton* s = req.mutable_skeleton();
  s->mutable_nodes()->Reserve(n);
  for (int i = 0; i < n; ++i) {
    v1::Node* node = s->add_nodes();
    node->set_id(i);
    node->mutable_position()->set_x(i);
    node->mutable_position()->set_y((i * 7919) % 13);
    node->set_radius(0.5);
    if (i > 0) {
      v1::Link* l = s->add_links();
      l->set_a(i - 1);
      l->set_b(i);
    }
  }
  s->set_next_id(n);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(5));
  v1::Document d;
  grpc::Status st = docs->CreateDocument(&ctx, req, &d);
  if (!st.ok()) {
    std::fprintf(stderr, "create failed: %s\n", st.error_message().c_str());
    std::exit(1);
  }
  return d.id();
}

std::vector<double> TimeMoves(v1::EditService::Stub* edits, const std::string& doc, int n,
                              int nodes, v1::ApplyCommandsResponse* last = nullptr) {
  std::vector<double> us;
  us.reserve(n);
  for (int i = 0; i < n; ++i) {
    v1::ApplyCommandsRequest req = MoveRequest(doc, (i * 104729) % nodes, i % 2 ? 0.01 : -0.01);
    v1::ApplyCommandsResponse resp;
    grpc::ClientContext ctx;
    auto t0 = Clock::now();
    grpc::Status st = edits->ApplyCommands(&ctx, req, &resp);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (!st.ok()) {
      std::fprintf(stderr, "move failed: %s\n", st.error_message().c_str());
      std::exit(1);
    }
    if (last) *last = resp;
  }
  return us;
}

// A read that touches no store: the server's floor for a unary call.
std::vector<double> TimeReads(v1::CollaborationService::Stub* collab, const std::string& doc,
                              int n) {
  std::vector<double> us;
  us.reserve(n);
  for (int i = 0; i < n; ++i) {
    v1::SelectionHistoryRequest req;
    req.set_document(doc);
    v1::Selection resp;
    grpc::ClientContext ctx;
    auto t0 = Clock::now();
    grpc::Status st = collab->GetSelection(&ctx, req, &resp);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (!st.ok()) {
      std::fprintf(stderr, "read failed: %s\n", st.error_message().c_str());
      std::exit(1);
    }
  }
  return us;
}

std::vector<double> TimeEchoes(skeletonlab::bench::Echo::Stub* echo, const std::string& doc,
                               int n, int nodes) {
  std::vector<double> us;
  us.reserve(n);
  for (int i = 0; i < n; ++i) {
    v1::ApplyCommandsRequest req = MoveRequest(doc, (i * 104729) % nodes, 0.01);
    v1::ApplyCommandsResponse resp;
    grpc::ClientContext ctx;
    auto t0 = Clock::now();
    grpc::Status st = echo->Echo(&ctx, req, &resp);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    if (!st.ok()) std::exit(1);
  }
  return us;
}

// One unary call through the generic stub, as a client that knows nothing of
// the project sends it: the method's name and the request's bytes. Returns
// the round trip in microseconds (negative when the call failed).
double GenericCall(grpc::GenericStub* stub, const std::string& method, const std::string& bytes) {
  grpc::Slice slice(bytes);
  grpc::ByteBuffer req(&slice, 1);
  grpc::ByteBuffer resp;
  grpc::ClientContext ctx;
  std::promise<grpc::Status> done;
  auto t0 = Clock::now();
  stub->UnaryCall(&ctx, method, grpc::StubOptions(), &req, &resp,
                  [&done](grpc::Status st) { done.set_value(std::move(st)); });
  grpc::Status st = done.get_future().get();
  double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  return st.ok() ? us : -1;
}

// Edits per second from `clients` concurrent clients, each on its own
// channel, client c editing docs[c % docs.size()].
double Throughput(int port, const std::vector<std::string>& docs, int clients, int per) {
  std::atomic<int> done{0};
  auto t0 = Clock::now();
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      grpc::ChannelArguments a;
      a.SetInt("skeletonlab.client", c);  // a distinct channel per client
      auto ch = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(port),
                                          grpc::InsecureChannelCredentials(), a);
      auto stub = v1::EditService::NewStub(ch);
      TimeMoves(stub.get(), docs[c % docs.size()], per, 10'000);
      done += per;
    });
  }
  for (auto& t : threads) t.join();
  return done / std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

// Starts skeletonlab-server on 127.0.0.1:`port`: SQLite under `dir`, or the
// PostgreSQL `store` with leases of `lease` seconds.
pid_t StartServer(const std::string& binary, int port, const std::string& dir,
                  const std::string& sync, const std::string& store, const std::string& lease) {
  pid_t pid = fork();
  if (pid != 0) return pid;
  std::string listen = "127.0.0.1:" + std::to_string(port);
  if (store.empty())
    execl(binary.c_str(), binary.c_str(), "--listen", listen.c_str(), "--data-dir", dir.c_str(),
          "--log-level", "warning", "--max-watchers", "1000", "--sync", sync.c_str(),
          static_cast<char*>(nullptr));
  else
    execl(binary.c_str(), binary.c_str(), "--listen", listen.c_str(), "--store", store.c_str(),
          "--log-level", "warning", "--max-watchers", "1000", "--lease-seconds", lease.c_str(),
          static_cast<char*>(nullptr));
  _exit(127);
}

std::shared_ptr<grpc::Channel> ChannelTo(int port) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(1 << 30);
  args.SetMaxSendMessageSize(1 << 30);
  auto channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(port),
                                           grpc::InsecureChannelCredentials(), args);
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(30))) {
    std::fprintf(stderr, "the server on port %d did not start\n", port);
    std::exit(1);
  }
  return channel;
}

int main(int argc, char** argv) {
  std::string binary = SKELETONLAB_SERVER_BINARY;
  int edits_n = 2000;
  int big = 1'000'000;
  std::string sync = "normal";
  std::string store;
  std::string lease = "5";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--server-binary" && i + 1 < argc) binary = argv[++i];
    else if (a == "--edits" && i + 1 < argc) edits_n = std::atoi(argv[++i]);
    else if (a == "--big-nodes" && i + 1 < argc) big = std::atoi(argv[++i]);
    else if (a == "--sync" && i + 1 < argc) sync = argv[++i];
    else if (a == "--store" && i + 1 < argc) store = argv[++i];
    else if (a == "--lease-seconds" && i + 1 < argc) lease = argv[++i];
    else {
      std::fprintf(stderr, "usage: skeletonlab-bench [--server-binary PATH] [--edits N] "
                           "[--big-nodes N] [--sync normal|full] [--store URI] "
                           "[--lease-seconds S]\n");
      return 2;
    }
  }
  std::string dir = (std::filesystem::temp_directory_path() /
                     ("skeletonlab-bench-" + std::to_string(getpid())))
                        .string();
  int port = FreePort();
  pid_t pid = StartServer(binary, port, dir, sync, store, lease);
  auto channel = ChannelTo(port);
  auto docs = v1::DocumentService::NewStub(channel);
  auto edits = v1::EditService::NewStub(channel);
  auto collab = v1::CollaborationService::NewStub(channel);

  // 1. A one-node move on 10 000 nodes vs a bare echo of the same messages.
  std::string small = CreateChain(docs.get(), 10'000);
  v1::ApplyCommandsResponse typical;
  TimeMoves(edits.get(), small, 200, 10'000, &typical);  // warm up
  EchoImpl echo_impl(typical);
  int echo_port = 0;
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &echo_port);
  builder.RegisterService(&echo_impl);
  auto echo_server = builder.BuildAndStart();
  auto echo = skeletonlab::bench::Echo::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(echo_port), grpc::InsecureChannelCredentials()));
  TimeEchoes(echo.get(), small, 200, 10'000);  // warm up
  // Interleave rounds so both see the same machine state.
  TimeReads(collab.get(), small, 200);  // warm up
  std::vector<double> move_us, echo_us, read_us;
  for (int round = 0; round < 10; ++round) {
    auto m = TimeMoves(edits.get(), small, edits_n / 10, 10'000);
    auto e = TimeEchoes(echo.get(), small, edits_n / 10, 10'000);
    auto r = TimeReads(collab.get(), small, edits_n / 10);
    move_us.insert(move_us.end(), m.begin(), m.end());
    echo_us.insert(echo_us.end(), e.begin(), e.end());
    read_us.insert(read_us.end(), r.begin(), r.end());
  }
  Stats move10k = Summarize(move_us), echo10k = Summarize(echo_us), read10k = Summarize(read_us);

  // 2. The same move on a big document.
  auto t0 = Clock::now();
  std::string large = CreateChain(docs.get(), big);
  double create_s = std::chrono::duration<double>(Clock::now() - t0).count();
  TimeMoves(edits.get(), large, 200, big);
  Stats move1m = Summarize(TimeMoves(edits.get(), large, edits_n, big));

  // 3. A client that is not ours: raw bytes through the generic stub, the
  // edit and a health check alternated on one channel.
  std::vector<double> foreign_edit_us, health_us;
  {
    grpc::GenericStub generic(channel);
    for (int i = 0; i < edits_n + 200; ++i) {
      std::string edit =
          MoveRequest(small, (i * 7919) % 10'000, i % 2 ? 0.01 : -0.01).SerializeAsString();
      double e = GenericCall(&generic, "/skeletonlab.v1.EditService/ApplyCommands", edit);
      double h = GenericCall(&generic, "/grpc.health.v1.Health/Check", "");
      if (e < 0 || h < 0) {
        std::fprintf(stderr, "a generic call failed\n");
        return 1;
      }
      if (i < 200) continue;  // warm up
      foreign_edit_us.push_back(e);
      health_us.push_back(h);
    }
  }
  Stats foreign = Summarize(foreign_edit_us), health = Summarize(health_us);

  // 4. Throughput from 8 concurrent clients (each on its own channel): on one
  // document, and on 8 (one each).
  constexpr int kClients = 8;
  int per = std::max(1, edits_n / 2);
  double edits_per_s = Throughput(port, {small}, kClients, per);
  std::vector<std::string> eight;
  for (int c = 0; c < kClients; ++c) eight.push_back(CreateChain(docs.get(), 10'000));
  for (const std::string& d : eight) TimeMoves(edits.get(), d, 20, 10'000);  // load them
  double edits_per_s_8docs = Throughput(port, eight, kClients, per);

  // 5. Delivery to 32 watchers.
  constexpr int kWatchers = 32;
  int deliveries = std::min(500, edits_n);
  std::mutex mu;
  std::map<std::uint64_t, Clock::time_point> sent;  // revision -> request start
  std::vector<double> delivery_us;
  std::atomic<int> ready{0};
  std::vector<std::unique_ptr<grpc::ClientContext>> ctxs;
  std::vector<std::thread> watchers;
  v1::GetDocumentRequest get;
  get.set_id(small);
  v1::GetDocumentResponse cur;
  {
    grpc::ClientContext c;
    docs->GetDocument(&c, get, &cur);
  }
  std::uint64_t base = cur.revision();
  for (int w = 0; w < kWatchers; ++w) {
    ctxs.push_back(std::make_unique<grpc::ClientContext>());
    watchers.emplace_back([&, w] {
      auto stub = v1::DocumentService::NewStub(channel);
      v1::WatchRequest wr;
      wr.set_id(small);
      wr.set_from_revision(base);
      auto reader = stub->Watch(ctxs[w].get(), wr);
      v1::WatchEvent e;
      bool counted = false;
      while (reader->Read(&e)) {
        if (!counted) {
          ++ready;
          counted = true;
        }
        if (!e.has_change()) continue;
        auto now = Clock::now();
        std::lock_guard lock(mu);
        auto it = sent.find(e.change().revision());
        if (it != sent.end())
          delivery_us.push_back(std::chrono::duration<double, std::micro>(now - it->second).count());
        if (e.change().revision() >= base + deliveries) break;
      }
      ctxs[w]->TryCancel();
      reader->Finish();
    });
  }
  // Each watcher receives a presence event first; wait until all are subscribed.
  auto wait_until = Clock::now() + std::chrono::seconds(20);
  while (ready < kWatchers && Clock::now() < wait_until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  for (int i = 0; i < deliveries; ++i) {
    v1::ApplyCommandsRequest req = MoveRequest(small, i % 10'000, 0.01);
    v1::ApplyCommandsResponse resp;
    grpc::ClientContext c;
    auto t = Clock::now();
    {
      std::lock_guard lock(mu);
      sent[base + i + 1] = t;
    }
    edits->ApplyCommands(&c, req, &resp);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  for (auto& t : watchers) t.join();
  Stats delivery = Summarize(delivery_us);

  // 6. A second instance on the same database: every call to it for the
  // documents above is forwarded to their holder. Then kill -9 of the holder,
  // and the time until the second instance accepts an edit.
  Stats forwarded{};
  double forwarded_per_s = 0, takeover_s = -1;
  if (!store.empty()) {
    int port2 = FreePort();
    pid_t pid2 = StartServer(binary, port2, dir, sync, store, lease);
    auto channel2 = ChannelTo(port2);
    auto edits2 = v1::EditService::NewStub(channel2);
    TimeMoves(edits2.get(), small, 200, 10'000);  // warm up
    forwarded = Summarize(TimeMoves(edits2.get(), small, edits_n, 10'000));
    forwarded_per_s = Throughput(port2, {small}, kClients, per);
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    auto killed = Clock::now();
    for (int i = 0; Clock::now() - killed < std::chrono::seconds(120); ++i) {
      v1::ApplyCommandsRequest req = MoveRequest(small, i % 10'000, 0.01);
      v1::ApplyCommandsResponse resp;
      grpc::ClientContext c;
      c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
      if (edits2->ApplyCommands(&c, req, &resp).ok()) {
        takeover_s = std::chrono::duration<double>(Clock::now() - killed).count();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    pid = pid2;
  }

  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  std::filesystem::remove_all(dir);
  echo_server->Shutdown();

  double ratio = move10k.p50 / echo10k.p50;
  double ratio99 = move10k.p99 / echo10k.p99;
  double size_ratio = move1m.p50 / move10k.p50;
  std::printf("%-44s %10s %10s\n", "measure", "p50", "p99");
  std::printf("%-44s %8.1fus %8.1fus\n", "bare gRPC echo (same messages)", echo10k.p50, echo10k.p99);
  std::printf("%-44s %8.1fus %8.1fus\n", "a read with no store access (GetSelection)",
              read10k.p50, read10k.p99);
  std::printf("%-44s %8.1fus %8.1fus\n", "one-node move, 10 000 nodes", move10k.p50, move10k.p99);
  std::printf("%-44s %8.1fus %8.1fus\n", "one-node move, big document", move1m.p50, move1m.p99);
  std::printf("%-44s %8.1fus %8.1fus\n", "delivery to 32 watchers", delivery.p50, delivery.p99);
  std::printf("%-44s %8.1fus %8.1fus\n", "generic client: health check", health.p50, health.p99);
  std::printf("%-44s %8.1fus %8.1fus\n", "generic client: the same move", foreign.p50, foreign.p99);
  std::printf("move/echo ratio p50 %.2f (p99 %.2f), target <= 1.3\n", ratio, ratio99);
  std::printf("big/10k move ratio p50 %.2f, target <= 1.5 (big document: %d nodes, created in "
              "%.2f s)\n", size_ratio, big, create_s);
  std::printf("generic client: the move costs %.1f us over the health check at p50, target <= 40\n",
              foreign.p50 - health.p50);
  std::printf("edits per second, 8 clients: %.0f on one document, %.0f on 8 documents\n",
              edits_per_s, edits_per_s_8docs);
  if (!store.empty()) {
    std::printf("%-44s %8.1fus %8.1fus\n", "one-node move forwarded to the holder",
                forwarded.p50, forwarded.p99);
    std::printf("edits per second, 8 clients through the other instance: %.0f\n",
                forwarded_per_s);
    std::printf("takeover after kill -9 of the holder: first edit accepted after %.2f s "
                "(lease %s s)\n", takeover_s, lease.c_str());
  }
  std::printf(
      "{\"echo_p50_us\":%.1f,\"echo_p99_us\":%.1f,\"read_p50_us\":%.1f,\"read_p99_us\":%.1f,"
      "\"move_10k_p50_us\":%.1f,\"move_10k_p99_us\":%.1f,"
      "\"move_big_p50_us\":%.1f,\"move_big_p99_us\":%.1f,\"big_nodes\":%d,\"move_echo_ratio\":%.3f,"
      "\"move_echo_ratio_p99\":%.3f,\"big_small_ratio\":%.3f,\"edits_per_second_8_clients\":%.0f,"
      "\"delivery_p50_us\":%.1f,\"delivery_p99_us\":%.1f,\"watchers\":%d,"
      "\"edits_per_second_8_documents\":%.0f,\"generic_health_p50_us\":%.1f,"
      "\"generic_move_p50_us\":%.1f,\"generic_move_over_health_us\":%.1f,"
      "\"forwarded_move_p50_us\":%.1f,\"forwarded_move_p99_us\":%.1f,"
      "\"forwarded_edits_per_second_8_clients\":%.0f,\"takeover_seconds\":%.2f}\n",
      echo10k.p50, echo10k.p99, read10k.p50, read10k.p99, move10k.p50, move10k.p99, move1m.p50, move1m.p99, big, ratio,
      ratio99, size_ratio, edits_per_s, delivery.p50, delivery.p99, kWatchers, edits_per_s_8docs,
      health.p50, foreign.p50, foreign.p50 - health.p50, forwarded.p50, forwarded.p99,
      forwarded_per_s, takeover_s);
  return 0;
}
