// skeletonlab-isolation-bench: isolation and memory of a real skeletonlab-server
// process.
//
// Prints a table and one JSON object (last line of stdout):
//   1. Isolation: the latency (p50/p99/max) of a GetDocument of a big document
//      A, a GetDocument of a small document B and a one-node move on B, as user
//      "bob", idle and while user "alice" runs a long smooth on A; the ratios
//      during/idle, the smooth's duration, and a new channel's first call
//      (connect + GetDocument B) idle and during the smooth.
//   2. Memory: the server's VmRSS after creating and opening an M-node
//      document, then after each of eight whole-skeleton smooths (iterations=1),
//      and the ratio final/after-open (target < 2.0).
//   3. Writers beside a stalled watcher: the time (mean, p50/p99/max) of an
//      edit that moves every node of a W-node chain, E edits each with no
//      watcher, with a watcher that read its snapshot and then nothing (on a
//      server with --watch-queue 16, so that it falls behind and gets a RESYNC
//      snapshot), and after that watcher caught up and left; the ratios to the
//      edits with no watcher, and whether the RESYNC came.
// It is a benchmark, not a test: it asserts nothing.
//
//   skeletonlab-isolation-bench [--server-binary PATH] [--nodes N]
//       [--memory-nodes N] [--smooth-iterations N] [--long-op-seconds S]
//       [--watch-nodes W] [--watch-edits E]
//       [--skip-memory] [--skip-isolation] [--skip-stalled-watcher]
//
// Without --smooth-iterations the long smooth's iterations are calibrated (a
// 50-iteration smooth of A, timed idle) so that it takes about
// --long-op-seconds (default 5).
#include <grpc/grpc.h>
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "skeletonlab/v1/documents.grpc.pb.h"
#include "skeletonlab/v1/editing.grpc.pb.h"
#include "testing/free_port.h"

namespace v1 = skeletonlab::v1;
using Clock = std::chrono::steady_clock;
using skeletonlab::testing::FreePort;

namespace {

constexpr int kMaxMessage = 1 << 30;

struct Stats {
  double p50 = 0, p99 = 0, max = 0, mean = 0;
  std::size_t n = 0;
};

Stats Summarize(std::vector<double> us) {
  Stats s;
  s.n = us.size();
  if (us.empty()) return s;
  for (double x : us) s.mean += x / static_cast<double>(us.size());
  std::sort(us.begin(), us.end());
  s.p50 = us[us.size() / 2];
  s.p99 = us[std::min(us.size() - 1, static_cast<std::size_t>(us.size() * 0.99))];
  s.max = us.back();
  return s;
}

double Us(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// A server process on a free port with a fresh data directory.
struct ServerProcess {
  pid_t pid = -1;
  int port = 0;
  std::string dir;

  // `extra`: more server arguments.
  bool Start(const std::string& binary, const std::string& tag,
             std::vector<std::string> extra = {}) {
    dir = (std::filesystem::temp_directory_path() /
           ("skeletonlab-isolation-" + tag + "-" + std::to_string(getpid())))
              .string();
    std::filesystem::remove_all(dir);
    port = FreePort();
    pid = fork();
    if (pid == 0) {
      std::vector<std::string> args = {binary, "--listen", "127.0.0.1:" + std::to_string(port),
                                       "--data-dir", dir, "--log-level", "warning",
                                       "--max-message-bytes", std::to_string(kMaxMessage)};
      args.insert(args.end(), extra.begin(), extra.end());
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    auto ch = Channel();
    if (!ch->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(30))) {
      std::fprintf(stderr, "the server did not start (%s)\n", binary.c_str());
      Stop();
      return false;
    }
    return true;
  }

  // A channel of its own (not sharing a subchannel with any other) when `fresh`.
  std::shared_ptr<grpc::Channel> Channel(bool fresh = false) const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(kMaxMessage);
    args.SetMaxSendMessageSize(kMaxMessage);
    if (fresh) args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    return grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(port),
                                     grpc::InsecureChannelCredentials(), args);
  }

  // VmRSS (or another /proc/<pid>/status field) in MiB.
  double StatusMiB(const std::string& field = "VmRSS") const {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind(field + ":", 0) == 0)
        return std::atof(line.c_str() + field.size() + 1) / 1024.0;
    return 0;
  }

  void Stop() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
      pid = -1;
    }
    std::filesystem::remove_all(dir);
  }
};

std::unique_ptr<grpc::ClientContext> As(const std::string& user, int deadline_s = 60) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->AddMetadata("x-skeletonlab-user", user);
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(deadline_s));
  return ctx;
}

void Check(const grpc::Status& st, const char* what) {
  if (st.ok()) return;
  std::fprintf(stderr, "%s failed: %s\n", what, st.error_message().c_str());
  std::exit(1);
}

// Node i at x=i, radius 0.25, links i-1..i (as ChainProto in testing/chain_proto.h).
std::string CreateChain(v1::DocumentService::Stub* docs, int n, const std::string& name) {
  v1::CreateDocumentRequest req;
  req.set_name(name);
  v1::Skeleton* s = req.mutable_skeleton();
  s->mutable_nodes()->Reserve(n);
  s->mutable_links()->Reserve(n);
  for (int i = 0; i < n; ++i) {
    v1::Node* node = s->add_nodes();
    node->set_id(i);
    // A helix, so that every smooth moves every interior node again (a
    // straight chain gives smoothing nothing to do, a zigzag is flat after one).
    node->mutable_position()->set_x(i);
    node->mutable_position()->set_y(std::sin(0.7 * i));
    node->mutable_position()->set_z(std::cos(0.7 * i));
    node->set_radius(0.25);
    if (i > 0) {
      v1::Link* l = s->add_links();
      l->set_a(i - 1);
      l->set_b(i);
    }
  }
  s->set_next_id(n);
  v1::Document d;
  Check(docs->CreateDocument(As("alice", 600).get(), req, &d), "CreateDocument");
  return d.id();
}

v1::ApplyCommandsRequest Smooth(const std::string& doc, std::uint32_t iterations) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  req.add_commands()->mutable_smooth()->set_iterations(iterations);  // all branches
  return req;
}

double TimeGet(v1::DocumentService::Stub* docs, const std::string& doc) {
  v1::GetDocumentRequest req;
  req.set_id(doc);
  v1::GetDocumentResponse resp;
  auto t0 = Clock::now();
  Check(docs->GetDocument(As("bob").get(), req, &resp), "GetDocument");
  return Us(t0);
}

double TimeMove(v1::EditService::Stub* edits, const std::string& doc, int i) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  auto* m = req.add_commands()->mutable_move();
  m->add_nodes((i * 37) % 100);
  m->mutable_translation()->set_x(i % 2 ? 0.01 : -0.01);
  v1::ApplyCommandsResponse resp;
  auto t0 = Clock::now();
  Check(edits->ApplyCommands(As("bob").get(), req, &resp), "ApplyCommands move");
  return Us(t0);
}

// A new channel's first call: connect + GetDocument.
double TimeFreshChannel(const ServerProcess& server, const std::string& doc) {
  auto t0 = Clock::now();
  auto stub = v1::DocumentService::NewStub(server.Channel(/*fresh=*/true));
  v1::GetDocumentRequest req;
  req.set_id(doc);
  v1::GetDocumentResponse resp;
  auto ctx = As("carol");
  ctx->set_wait_for_ready(true);
  Check(stub->GetDocument(ctx.get(), req, &resp), "GetDocument on a new channel");
  return Us(t0);
}

struct Series {
  std::vector<double> get_a, get_b, move_b, fresh;
};

struct IsolationResult {
  bool ran = false;
  int nodes = 0, iterations = 0;
  Stats idle[4], busy[4];
  double long_s = 0;
  std::string long_status;
  int cycles = 0;
};

const char* kNames[4] = {"GetDocument A (big)", "GetDocument B (100 nodes)",
                         "ApplyCommands move on B", "new channel + GetDocument B"};
const char* kKeys[4] = {"get_a", "get_b", "move_b", "new_channel"};

IsolationResult RunIsolation(const std::string& binary, int nodes, int iterations,
                             double long_op_s) {
  IsolationResult r;
  r.nodes = nodes;
  ServerProcess server;
  if (!server.Start(binary, "iso")) std::exit(1);
  auto channel = server.Channel();
  auto docs = v1::DocumentService::NewStub(channel);
  auto edits = v1::EditService::NewStub(channel);
  std::string a = CreateChain(docs.get(), nodes, "A");
  std::string b = CreateChain(docs.get(), 100, "B");

  // Idle.
  for (int i = 0; i < 20; ++i) {  // warm up
    TimeGet(docs.get(), a);
    TimeGet(docs.get(), b);
    TimeMove(edits.get(), b, i);
  }
  Series idle;
  for (int i = 0; i < 200; ++i) idle.get_a.push_back(TimeGet(docs.get(), a));
  for (int i = 0; i < 200; ++i) idle.get_b.push_back(TimeGet(docs.get(), b));
  for (int i = 0; i < 200; ++i) idle.move_b.push_back(TimeMove(edits.get(), b, i));
  for (int i = 0; i < 20; ++i) idle.fresh.push_back(TimeFreshChannel(server, b));
  if (iterations <= 0) {  // calibrate
    constexpr int kProbe = 50;
    v1::ApplyCommandsResponse resp;
    auto t0 = Clock::now();
    Check(edits->ApplyCommands(As("alice", 600).get(), Smooth(a, kProbe), &resp),
          "calibration smooth");
    double s = std::chrono::duration<double>(Clock::now() - t0).count();
    double scaled = kProbe * long_op_s / std::max(s, 1e-3);
    iterations = static_cast<int>(std::clamp(scaled, 1.0, 1e6));
  }
  r.iterations = iterations;

  // During a long smooth of A by alice (on a channel of its own).
  std::atomic<bool> done{false};
  grpc::Status long_status;
  auto long_start = Clock::now();
  std::thread runner([&] {
    auto stub = v1::EditService::NewStub(server.Channel(/*fresh=*/true));
    v1::ApplyCommandsResponse resp;
    long_status = stub->ApplyCommands(As("alice", 3600).get(), Smooth(a, iterations), &resp);
    r.long_s = std::chrono::duration<double>(Clock::now() - long_start).count();
    done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // let it start
  Series busy;
  // A sample counts only if the smooth was still running when it ended.
  auto keep = [&](std::vector<double>& v, double us) {
    if (!done) v.push_back(us);
  };
  for (int i = 0; !done; ++i) {
    keep(busy.get_a, TimeGet(docs.get(), a));
    keep(busy.get_b, TimeGet(docs.get(), b));
    keep(busy.move_b, TimeMove(edits.get(), b, i));
    if (i % 10 == 0) keep(busy.fresh, TimeFreshChannel(server, b));
    ++r.cycles;
  }
  runner.join();
  r.long_status = long_status.ok() ? "OK" : long_status.error_message();

  std::vector<double>* is[4] = {&idle.get_a, &idle.get_b, &idle.move_b, &idle.fresh};
  std::vector<double>* bs[4] = {&busy.get_a, &busy.get_b, &busy.move_b, &busy.fresh};
  for (int k = 0; k < 4; ++k) r.idle[k] = Summarize(*is[k]), r.busy[k] = Summarize(*bs[k]);
  r.ran = true;
  server.Stop();
  return r;
}

struct MemoryResult {
  bool ran = false;
  int nodes = 0;
  double empty = 0, after_create = 0, after_open = 0, peak = 0;
  std::vector<double> after_smooth;
  std::vector<double> smooth_s;
  double create_s = 0;
};

MemoryResult RunMemory(const std::string& binary, int nodes) {
  MemoryResult r;
  r.nodes = nodes;
  ServerProcess server;
  if (!server.Start(binary, "mem")) std::exit(1);
  auto channel = server.Channel();
  auto docs = v1::DocumentService::NewStub(channel);
  auto edits = v1::EditService::NewStub(channel);
  r.empty = server.StatusMiB();
  auto t0 = Clock::now();
  std::string doc = CreateChain(docs.get(), nodes, "M");
  r.create_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  r.after_create = server.StatusMiB();
  TimeGet(docs.get(), doc);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  r.after_open = server.StatusMiB();
  for (int i = 0; i < 8; ++i) {
    v1::ApplyCommandsResponse resp;
    auto s0 = Clock::now();
    Check(edits->ApplyCommands(As("alice", 600).get(), Smooth(doc, 1), &resp), "smooth");
    r.smooth_s.push_back(std::chrono::duration<double>(Clock::now() - s0).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    r.after_smooth.push_back(server.StatusMiB());
  }
  r.peak = server.StatusMiB("VmHWM");
  r.ran = true;
  server.Stop();
  return r;
}

struct StalledResult {
  bool ran = false;
  int nodes = 0, edits = 0;
  Stats none, stalled, after;
  bool resynced = false;
  // The watcher's last revision, and the document's after the stalled edits.
  std::uint64_t caught_up = 0, latest = 0;
};

const char* kStalledNames[3] = {"no watcher", "a stalled watcher", "after it caught up and left"};
const char* kStalledKeys[3] = {"none", "stalled", "after"};

StalledResult RunStalledWatcher(const std::string& binary, int nodes, int edits) {
  StalledResult r;
  r.nodes = nodes;
  r.edits = edits;
  ServerProcess server;
  if (!server.Start(binary, "watch", {"--watch-queue", "16"})) std::exit(1);
  auto channel = server.Channel();
  auto docs = v1::DocumentService::NewStub(channel);
  auto edit_stub = v1::EditService::NewStub(channel);
  std::string doc = CreateChain(docs.get(), nodes, "W");
  // Every edit moves every node, so that the changes a watcher does not read
  // soon exceed what the transport buffers.
  v1::ApplyCommandsRequest all;
  all.set_document(doc);
  auto* m = all.add_commands()->mutable_move();
  for (int i = 0; i < nodes; ++i) m->add_nodes(i);
  m->mutable_translation()->set_z(0.1);
  std::uint64_t revision = 0;
  auto time_edits = [&](int n) {
    std::vector<double> us;
    for (int i = 0; i < n; ++i) {
      v1::ApplyCommandsResponse resp;
      auto t0 = Clock::now();
      Check(edit_stub->ApplyCommands(As("writer").get(), all, &resp), "ApplyCommands move all");
      us.push_back(Us(t0));
      revision = resp.revision();
    }
    return Summarize(std::move(us));
  };
  time_edits(10);  // warm up
  r.none = time_edits(edits);

  auto ctx = As("slow", 3600);
  v1::WatchRequest wr;
  wr.set_id(doc);
  auto reader = docs->Watch(ctx.get(), wr);
  v1::WatchEvent e;
  if (!reader->Read(&e) || !e.has_snapshot()) {
    std::fprintf(stderr, "the watcher got no snapshot\n");
    std::exit(1);
  }
  r.stalled = time_edits(edits);
  r.latest = revision;
  // Now read: past the queue's overflow the watcher gets a RESYNC snapshot.
  while (r.caught_up < r.latest && reader->Read(&e)) {
    if (e.has_snapshot()) {
      r.resynced = r.resynced || e.snapshot().reason() == v1::Snapshot::RESYNC;
      r.caught_up = e.snapshot().revision();
    } else if (e.has_change()) {
      r.caught_up = e.change().revision();
    }
  }
  ctx->TryCancel();
  reader->Finish();
  r.after = time_edits(edits);
  r.ran = true;
  server.Stop();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string binary = SKELETONLAB_SERVER_BINARY;
  int nodes = 200'000, memory_nodes = 1'000'000, iterations = 0;
  int watch_nodes = 2000, watch_edits = 150;
  double long_op_s = 5;
  bool skip_memory = false, skip_isolation = false, skip_stalled = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--server-binary" && i + 1 < argc)
      binary = argv[++i];
    else if (a == "--nodes" && i + 1 < argc)
      nodes = std::atoi(argv[++i]);
    else if (a == "--memory-nodes" && i + 1 < argc)
      memory_nodes = std::atoi(argv[++i]);
    else if (a == "--smooth-iterations" && i + 1 < argc)
      iterations = std::atoi(argv[++i]);
    else if (a == "--long-op-seconds" && i + 1 < argc)
      long_op_s = std::atof(argv[++i]);
    else if (a == "--watch-nodes" && i + 1 < argc)
      watch_nodes = std::atoi(argv[++i]);
    else if (a == "--watch-edits" && i + 1 < argc)
      watch_edits = std::atoi(argv[++i]);
    else if (a == "--skip-memory")
      skip_memory = true;
    else if (a == "--skip-isolation")
      skip_isolation = true;
    else if (a == "--skip-stalled-watcher")
      skip_stalled = true;
    else {
      std::fprintf(stderr,
                   "usage: skeletonlab-isolation-bench [--server-binary PATH] [--nodes N] "
                   "[--memory-nodes N] [--smooth-iterations N] [--long-op-seconds S] "
                   "[--watch-nodes W] [--watch-edits E] "
                   "[--skip-memory] [--skip-isolation] [--skip-stalled-watcher]\n");
      return 2;
    }
  }
  signal(SIGPIPE, SIG_IGN);

  IsolationResult iso;
  MemoryResult mem;
  if (!skip_isolation) iso = RunIsolation(binary, nodes, iterations, long_op_s);
  if (!skip_memory) mem = RunMemory(binary, memory_nodes);
  StalledResult stalled;
  if (!skip_stalled && watch_nodes > 0 && watch_edits > 0)
    stalled = RunStalledWatcher(binary, watch_nodes, watch_edits);

  std::string json = "{";
  char buf[512];
  if (iso.ran) {
    std::printf(
        "isolation: A = %d-node chain, B = 100 nodes; alice smooths A (%d iterations): "
        "%.2f s, %s; %d measurement cycles during it\n",
        iso.nodes, iso.iterations, iso.long_s, iso.long_status.c_str(), iso.cycles);
    std::printf("%-30s %26s %32s %22s\n", "", "idle p50 / p99 / max (us)",
                "during smooth p50 / p99 / max (us)", "ratio p50 / p99 / max");
    for (int k = 0; k < 4; ++k) {
      const Stats &i = iso.idle[k], &b = iso.busy[k];
      auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
      std::printf("%-30s %8.0f %8.0f %8.0f  %8.0f %8.0f %8.0f (n=%4zu)  %6.2f %6.2f %6.2f\n",
                  kNames[k], i.p50, i.p99, i.max, b.p50, b.p99, b.max, b.n, ratio(b.p50, i.p50),
                  ratio(b.p99, i.p99), ratio(b.max, i.max));
      std::snprintf(buf, sizeof buf,
                    "\"%s_idle_p50_us\":%.1f,\"%s_idle_p99_us\":%.1f,\"%s_idle_max_us\":%.1f,"
                    "\"%s_busy_p50_us\":%.1f,\"%s_busy_p99_us\":%.1f,\"%s_busy_max_us\":%.1f,"
                    "\"%s_busy_samples\":%zu,\"%s_ratio_p50\":%.3f,\"%s_ratio_p99\":%.3f,"
                    "\"%s_ratio_max\":%.3f,",
                    kKeys[k], i.p50, kKeys[k], i.p99, kKeys[k], i.max, kKeys[k], b.p50, kKeys[k],
                    b.p99, kKeys[k], b.max, kKeys[k], b.n, kKeys[k], ratio(b.p50, i.p50), kKeys[k],
                    ratio(b.p99, i.p99), kKeys[k], ratio(b.max, i.max));
      json += buf;
    }
    std::snprintf(buf, sizeof buf,
                  "\"nodes\":%d,\"smooth_iterations\":%d,\"long_op_s\":%.3f,\"long_op_ok\":%s,"
                  "\"busy_cycles\":%d,",
                  iso.nodes, iso.iterations, iso.long_s, iso.long_status == "OK" ? "true" : "false",
                  iso.cycles);
    json += buf;
  }
  if (mem.ran) {
    double final_ratio = mem.after_open > 0 ? mem.after_smooth.back() / mem.after_open : 0;
    std::printf("memory: %d-node chain (created in %.2f s), server VmRSS in MiB\n", mem.nodes,
                mem.create_s);
    std::printf("  %-24s %9.1f\n", "empty server", mem.empty);
    std::printf("  %-24s %9.1f\n", "after create", mem.after_create);
    std::printf("  %-24s %9.1f\n", "after open (GetDocument)", mem.after_open);
    std::string arr;
    for (std::size_t i = 0; i < mem.after_smooth.size(); ++i) {
      std::printf("  after smooth %-11zu %9.1f   (smooth took %.2f s)\n", i + 1,
                  mem.after_smooth[i], mem.smooth_s[i]);
      std::snprintf(buf, sizeof buf, "%s%.1f", i ? "," : "", mem.after_smooth[i]);
      arr += buf;
    }
    std::printf("  %-24s %9.1f\n", "peak (VmHWM)", mem.peak);
    std::printf("  final/after-open ratio %.2f, target < 2.0\n", final_ratio);
    std::snprintf(buf, sizeof buf,
                  "\"memory_nodes\":%d,\"rss_empty_mib\":%.1f,\"rss_after_create_mib\":%.1f,"
                  "\"rss_after_open_mib\":%.1f,\"rss_peak_mib\":%.1f,\"rss_final_open_ratio\":%.3f,"
                  "\"rss_after_smooth_mib\":[",
                  mem.nodes, mem.empty, mem.after_create, mem.after_open, mem.peak, final_ratio);
    json += buf + arr + "],";
  }
  if (stalled.ran) {
    std::printf(
        "stalled watcher: %d edits each moving every node of a %d-node chain (--watch-queue 16); "
        "RESYNC %s, the watcher caught up to revision %llu of %llu\n",
        stalled.edits, stalled.nodes, stalled.resynced ? "received" : "NOT received",
        static_cast<unsigned long long>(stalled.caught_up),
        static_cast<unsigned long long>(stalled.latest));
    std::printf("  %-28s %10s %26s %22s\n", "per-edit time", "mean (us)",
                "p50 / p99 / max (us)", "ratio mean / p50");
    const Stats* s[3] = {&stalled.none, &stalled.stalled, &stalled.after};
    auto ratio = [](double x, double y) { return y > 0 ? x / y : 0.0; };
    for (int k = 0; k < 3; ++k) {
      std::printf("  %-28s %10.0f %8.0f %8.0f %8.0f  %10.2f %6.2f\n", kStalledNames[k],
                  s[k]->mean, s[k]->p50, s[k]->p99, s[k]->max, ratio(s[k]->mean, s[0]->mean),
                  ratio(s[k]->p50, s[0]->p50));
      std::snprintf(buf, sizeof buf,
                    "\"watch_%s_mean_us\":%.1f,\"watch_%s_p50_us\":%.1f,\"watch_%s_p99_us\":%.1f,"
                    "\"watch_%s_max_us\":%.1f,\"watch_%s_ratio_mean\":%.3f,"
                    "\"watch_%s_ratio_p50\":%.3f,",
                    kStalledKeys[k], s[k]->mean, kStalledKeys[k], s[k]->p50, kStalledKeys[k],
                    s[k]->p99, kStalledKeys[k], s[k]->max, kStalledKeys[k],
                    ratio(s[k]->mean, s[0]->mean), kStalledKeys[k], ratio(s[k]->p50, s[0]->p50));
      json += buf;
    }
    std::snprintf(buf, sizeof buf, "\"watch_nodes\":%d,\"watch_edits\":%d,\"watch_resync\":%s,",
                  stalled.nodes, stalled.edits, stalled.resynced ? "true" : "false");
    json += buf;
  }
  if (json.back() == ',') json.pop_back();
  json += "}";
  std::printf("%s\n", json.c_str());
  return 0;
}
