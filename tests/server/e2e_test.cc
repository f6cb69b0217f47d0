// End to end: the real skeletonlab-server process on a port. Durability across
// kill -9 and restarts, graceful shutdown, concurrent writers and watchers whose
// replicas converge, a stalled watcher that gets a resync, and a cancelled long
// operation that leaves no trace.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <map>
#include <set>
#include <thread>

#include "server_test_util.h"
#include "testing/free_port.h"

namespace skeletonlab::testing {
namespace {

// The server binary as a child process.
class ServerProcess {
 public:
  explicit ServerProcess(std::string data_dir, std::vector<std::string> extra = {})
      : data_dir_(std::move(data_dir)), extra_(std::move(extra)) {
    port_ = FreePort();
    Start();
  }
  ~ServerProcess() {
    if (pid_ > 0) Kill(SIGKILL);
  }
  void Start() {
    pid_ = fork();
    if (pid_ == 0) {
      std::string listen = "127.0.0.1:" + std::to_string(port_);
      std::vector<std::string> args = {SKELETONLAB_SERVER_BINARY, "--listen", listen,
                                       "--data-dir", data_dir_, "--log-level", "warning"};
      args.insert(args.end(), extra_.begin(), extra_.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(port_),
                                   grpc::InsecureChannelCredentials());
    ASSERT_TRUE(channel_->WaitForConnected(std::chrono::system_clock::now() +
                                           std::chrono::seconds(20)))
        << "the server did not come up";
  }
  // Sends `sig` and waits; returns the exit status (or -signal).
  int Kill(int sig) {
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return -WTERMSIG(status);
  }
  std::shared_ptr<grpc::Channel> channel() { return channel_; }

 private:
  std::string data_dir_;
  std::vector<std::string> extra_;
  int port_ = 0;
  pid_t pid_ = -1;
  std::shared_ptr<grpc::Channel> channel_;
};

std::string Create(grpc::Channel* ch, int n) {
  v1::CreateDocumentRequest req;
  *req.mutable_skeleton() = ChainProto(n);
  v1::Document d;
  EXPECT_TRUE(v1::DocumentService::NewStub(std::shared_ptr<grpc::Channel>(ch, [](auto*) {}))
                  ->CreateDocument(As("alice").get(), req, &d)
                  .ok());
  return d.id();
}

grpc::Status MoveNode(v1::EditService::Stub* edits, const std::string& doc,
                      const std::string& user, std::uint64_t node, double dx) {
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  auto* m = req.add_commands()->mutable_move();
  m->add_nodes(node);
  m->mutable_translation()->set_x(dx);
  v1::ApplyCommandsResponse resp;
  return edits->ApplyCommands(As(user).get(), req, &resp);
}

v1::Skeleton Fetch(grpc::Channel* ch, const std::string& doc) {
  v1::GetDocumentRequest req;
  req.set_id(doc);
  req.set_view(v1::FULL);
  v1::GetDocumentResponse resp;
  auto stub = v1::DocumentService::NewStub(std::shared_ptr<grpc::Channel>(ch, [](auto*) {}));
  EXPECT_TRUE(stub->GetDocument(As("alice").get(), req, &resp).ok());
  return resp.skeleton();
}

// A minimal replica: applies snapshots and deltas without any edit logic.
struct Replica {
  std::map<std::uint64_t, v1::Node> nodes;
  std::set<std::pair<std::uint64_t, std::uint64_t>> links;
  std::uint64_t revision = 0;
  std::uint64_t resyncs = 0;
  void Load(const v1::Skeleton& s, std::uint64_t rev) {
    nodes.clear();
    links.clear();
    for (const auto& n : s.nodes()) nodes[n.id()] = n;
    for (const auto& l : s.links()) links.insert({l.a(), l.b()});
    revision = rev;
  }
  void Apply(const v1::Change& c) {
    const v1::Delta& d = c.delta();
    for (const auto& l : d.removed_links()) links.erase({l.a(), l.b()});
    for (const auto& n : d.removed_nodes()) nodes.erase(n.id());
    for (const auto& n : d.added_nodes()) nodes[n.id()] = n;
    for (const auto& ch : d.changed_nodes()) nodes[ch.after().id()] = ch.after();
    for (const auto& l : d.added_links()) links.insert({l.a(), l.b()});
    revision = c.revision();
  }
  bool Equals(const v1::Skeleton& s) const {
    if (s.nodes_size() != static_cast<int>(nodes.size())) return false;
    if (s.links_size() != static_cast<int>(links.size())) return false;
    for (const auto& n : s.nodes()) {
      auto it = nodes.find(n.id());
      if (it == nodes.end() || it->second.SerializeAsString() != n.SerializeAsString()) return false;
    }
    for (const auto& l : s.links())
      if (!links.count({l.a(), l.b()})) return false;
    return true;
  }
};

TEST(EndToEndTest, AcknowledgedEditsSurviveKill9) {
  TempDir dir;
  std::string id, grown;
  constexpr int kEdits = 50;
  {
    ServerProcess p(dir.path() + "/data");
    id = Create(p.channel().get(), 10);
    auto edits = v1::EditService::NewStub(p.channel());
    for (int i = 0; i < kEdits; ++i)
      ASSERT_TRUE(MoveNode(edits.get(), id, "alice", i % 10, 1.0).ok());
    // A second document that grows by a node.
    grown = Create(p.channel().get(), 4);
    v1::ApplyCommandsRequest mid;
    mid.set_document(grown);
    mid.add_commands()->mutable_midpoint()->set_a(0);
    mid.mutable_commands(0)->mutable_midpoint()->set_b(1);
    v1::ApplyCommandsResponse mr;
    grpc::ClientContext ctx;
    ASSERT_TRUE(edits->ApplyCommands(&ctx, mid, &mr).ok());
    EXPECT_EQ(p.Kill(SIGKILL), -SIGKILL);
  }
  ServerProcess p(dir.path() + "/data");
  // The listing is right before either document is opened.
  {
    grpc::ClientContext ctx;
    v1::ListDocumentsResponse list;
    ASSERT_TRUE(v1::DocumentService::NewStub(p.channel())->ListDocuments(&ctx, {}, &list).ok());
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> listed;
    for (const auto& d : list.documents()) listed[d.id()] = {d.revision(), d.nodes()};
    EXPECT_EQ(listed[id], (std::pair<std::uint64_t, std::uint64_t>{kEdits, 10}));
    EXPECT_EQ(listed[grown], (std::pair<std::uint64_t, std::uint64_t>{1, 5}));
  }
  v1::GetDocumentRequest get;
  get.set_id(id);
  v1::GetDocumentResponse resp;
  ASSERT_TRUE(
      v1::DocumentService::NewStub(p.channel())->GetDocument(As("alice").get(), get, &resp).ok());
  EXPECT_EQ(resp.revision(), static_cast<std::uint64_t>(kEdits));
  v1::Skeleton s = Fetch(p.channel().get(), id);
  for (const auto& n : s.nodes()) EXPECT_DOUBLE_EQ(n.position().x(), n.id() + 5.0);
  // The undo stack survived too: alice can undo her latest move.
  v1::UndoRequest undo;
  undo.set_document(id);
  v1::UndoResponse ur;
  EXPECT_TRUE(v1::EditService::NewStub(p.channel())->Undo(As("alice").get(), undo, &ur).ok());
}

TEST(EndToEndTest, SigtermShutsDownGracefully) {
  TempDir dir;
  std::string id;
  {
    ServerProcess p(dir.path() + "/data");
    id = Create(p.channel().get(), 3);
    auto edits = v1::EditService::NewStub(p.channel());
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(MoveNode(edits.get(), id, "alice", 0, 1.0).ok());
    EXPECT_EQ(p.Kill(SIGTERM), 0);
  }
  // The rows the edits left behind were written at shutdown.
  ServerProcess p(dir.path() + "/data");
  grpc::ClientContext ctx;
  v1::ListDocumentsResponse list;
  ASSERT_TRUE(v1::DocumentService::NewStub(p.channel())->ListDocuments(&ctx, {}, &list).ok());
  ASSERT_EQ(list.documents_size(), 1);
  EXPECT_EQ(list.documents(0).revision(), 3u);
  EXPECT_EQ(list.documents(0).nodes(), 3u);
}

TEST(EndToEndTest, ConcurrentWritersAndWatchersConverge) {
  TempDir dir;
  ServerProcess p(dir.path() + "/data");
  constexpr int kNodes = 200, kWriters = 8, kWatchers = 8, kEditsEach = 40;
  std::string id = Create(p.channel().get(), kNodes);
  std::vector<Replica> replicas(kWatchers);
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::thread> watchers;
  std::atomic<int> ready{0};
  std::uint64_t final_revision = kWriters * kEditsEach;
  for (int w = 0; w < kWatchers; ++w) {
    contexts.push_back(As("watcher" + std::to_string(w)));
    watchers.emplace_back([&, w] {
      auto stub = v1::DocumentService::NewStub(p.channel());
      v1::WatchRequest wr;
      wr.set_id(id);
      auto reader = stub->Watch(contexts[w].get(), wr);
      v1::WatchEvent e;
      bool counted = false;
      while (reader->Read(&e)) {
        if (e.has_snapshot()) {
          replicas[w].Load(e.snapshot().skeleton(), e.snapshot().revision());
          if (!counted) {
            ++ready;
            counted = true;
          }
        } else if (e.has_change()) {
          EXPECT_EQ(e.change().revision(), replicas[w].revision + 1) << "a gap in the feed";
          replicas[w].Apply(e.change());
        }
        if (replicas[w].revision >= final_revision) break;
      }
      contexts[w]->TryCancel();
      reader->Finish();
    });
  }
  while (ready < kWatchers) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<std::thread> writers;
  for (int k = 0; k < kWriters; ++k) {
    writers.emplace_back([&, k] {
      auto edits = v1::EditService::NewStub(p.channel());
      for (int i = 0; i < kEditsEach; ++i)
        EXPECT_TRUE(MoveNode(edits.get(), id, "writer" + std::to_string(k),
                             (k * 31 + i * 7) % kNodes, 0.01 * (i + 1))
                        .ok());
    });
  }
  for (auto& t : writers) t.join();
  for (auto& t : watchers) t.join();
  v1::Skeleton truth = Fetch(p.channel().get(), id);
  for (int w = 0; w < kWatchers; ++w) {
    EXPECT_EQ(replicas[w].revision, final_revision);
    EXPECT_TRUE(replicas[w].Equals(truth)) << "watcher " << w << " diverged";
  }
}

// The writers' speed beside a stalled watcher is measured by
// skeletonlab-isolation-bench (tests/bench/isolation_bench.cc), not here.
TEST(EndToEndTest, StalledWatcherGetsResync) {
  TempDir dir;
  ServerProcess p(dir.path() + "/data", {"--watch-queue", "16"});
  constexpr int kNodes = 2000;
  std::string id = Create(p.channel().get(), kNodes);
  // A watcher that reads its snapshot and then nothing for a while. Each change
  // moves every node, so the unread changes exceed what the transport buffers.
  auto ctx = As("slow");
  auto stub = v1::DocumentService::NewStub(p.channel());
  v1::WatchRequest wr;
  wr.set_id(id);
  auto reader = stub->Watch(ctx.get(), wr);
  v1::WatchEvent e;
  ASSERT_TRUE(reader->Read(&e));
  ASSERT_TRUE(e.has_snapshot());
  auto edits = v1::EditService::NewStub(p.channel());
  v1::ApplyCommandsRequest all;
  all.set_document(id);
  auto* m = all.add_commands()->mutable_move();
  for (int i = 0; i < kNodes; ++i) m->add_nodes(i);
  m->mutable_translation()->set_z(0.1);
  for (int i = 0; i < 150; ++i) {
    v1::ApplyCommandsResponse resp;
    ASSERT_TRUE(edits->ApplyCommands(As("w").get(), all, &resp).ok()) << i;
  }
  // Now read: after the queue overflowed the watcher must see a RESYNC snapshot
  // at a revision near the latest, and be current afterwards.
  bool resynced = false;
  std::uint64_t revision = 0;
  while (reader->Read(&e)) {
    if (e.has_snapshot() && e.snapshot().reason() == v1::Snapshot::RESYNC) resynced = true;
    if (e.has_snapshot()) revision = e.snapshot().revision();
    if (e.has_change()) revision = e.change().revision();
    if (revision >= 150) break;
  }
  EXPECT_TRUE(resynced);
  EXPECT_EQ(revision, 150u);
  ctx->TryCancel();
  reader->Finish();
}

TEST(EndToEndTest, CancelledLongOperationLeavesNoTrace) {
  TempDir dir;
  ServerProcess p(dir.path() + "/data");
  std::string id = Create(p.channel().get(), 2000);
  auto edits = v1::EditService::NewStub(p.channel());
  grpc::ClientContext ctx;
  v1::ApplyCommandsRequest req;
  req.set_document(id);
  // Many heavy commands: cancelled after the first progress event.
  for (int i = 0; i < 200; ++i) {
    auto* r = req.add_commands()->mutable_resample();
    r->set_all(true);
    r->set_count(i % 2 == 0 ? 20000 : 2000);
  }
  auto reader = edits->ApplyCommandsWithProgress(&ctx, req);
  v1::ApplyCommandsEvent e;
  ASSERT_TRUE(reader->Read(&e));
  EXPECT_TRUE(e.has_progress());
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  grpc::Status st = reader->Finish();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::CANCELLED) << st.error_message();
  // Give the server a moment to wind the job down, then check nothing changed.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  v1::GetDocumentRequest get;
  get.set_id(id);
  v1::GetDocumentResponse resp;
  ASSERT_TRUE(
      v1::DocumentService::NewStub(p.channel())->GetDocument(As("alice").get(), get, &resp).ok());
  EXPECT_EQ(resp.revision(), 0u);
  EXPECT_EQ(resp.document().nodes(), 2000u);
}

}  // namespace
}  // namespace skeletonlab::testing
