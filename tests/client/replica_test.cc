// Replica against a real server process: it converges under concurrent
// writers, recovers from falling behind (resync snapshots), reconnects after
// a server restart resuming from its last revision, and stops for good on an
// unknown document.
#include "client/cpp/replica.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "server_process.h"
#include "testing/chain_proto.h"

namespace skeletonlab::client {
namespace {

using testing::ServerProcess;
using namespace std::chrono_literals;

std::shared_ptr<Connection> Connect(const std::string& address, const std::string& user = "") {
  ConnectionOptions o;
  o.address = address;
  o.user = user;
  auto c = Connection::Open(o);
  EXPECT_TRUE(c.ok());
  return *c;
}

std::string NewChain(Client& c, int n) {
  v1::CreateDocumentRequest req;
  req.set_name("replica-test");
  *req.mutable_skeleton() = testing::ChainProto(n, 0.1);
  auto d = c.CreateDocument(req);
  EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().ToString());
  return d.ok() ? d->id() : "";
}

// The server's document, as replica data, for comparison.
struct Truth {
  std::uint64_t revision = 0;
  std::unordered_map<std::uint64_t, ReplicaNode> nodes;
  std::vector<LinkPair> links;
};

Truth ReadTruth(Client& c, const std::string& doc) {
  v1::GetDocumentRequest req;
  req.set_id(doc);
  req.set_view(v1::FULL);
  auto r = c.GetDocument(req);
  EXPECT_TRUE(r.ok());
  Truth t;
  t.revision = r->revision();
  for (const v1::Node& n : r->skeleton().nodes()) t.nodes[n.id()] = ToReplicaNode(n);
  for (const v1::Link& l : r->skeleton().links())
    t.links.emplace_back(std::min(l.a(), l.b()), std::max(l.a(), l.b()));
  std::sort(t.links.begin(), t.links.end());
  return t;
}

void ExpectEqual(const Replica& replica, const Truth& truth, const char* name) {
  ReplicaData d = replica.Copy();
  EXPECT_EQ(d.revision, truth.revision) << name;
  EXPECT_EQ(d.nodes.size(), truth.nodes.size()) << name;
  std::size_t differing = 0;
  for (const auto& [id, n] : truth.nodes) {
    auto it = d.nodes.find(id);
    if (it == d.nodes.end() || !(it->second == n)) ++differing;
  }
  EXPECT_EQ(differing, 0u) << name << ": nodes that differ from the server's";
  EXPECT_EQ(d.SortedLinks(), truth.links) << name;
  EXPECT_EQ(d.link_count, truth.links.size()) << name;
}

// One writer: random edits on random ids (some refused, which is fine).
void Write(const std::string& address, const std::string& user, const std::string& doc, int batches,
           unsigned seed, std::atomic<int>* committed) {
  Client c(Connect(address, user));
  std::mt19937 rng(seed);
  for (int i = 0; i < batches; ++i) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc);
    std::uint64_t id = rng() % 60;
    switch (rng() % 5) {
      case 0: {
        v1::MoveOp* m = req.add_commands()->mutable_move();
        for (int k = 0; k < 10; ++k) m->add_nodes(rng() % 40);
        m->mutable_translation()->set_y(0.01 * static_cast<int>(rng() % 100));
        break;
      }
      case 1: {
        v1::SetRadiusOp* s = req.add_commands()->mutable_set_radius();
        s->add_nodes(id);
        s->set_mode(v1::SetRadiusOp::SCALE);
        s->set_value(1.1);
        break;
      }
      case 2: {
        v1::AddNodeOp* a = req.add_commands()->mutable_add_node();
        a->set_anchor(id);
        a->mutable_position()->set_z(1.0 + static_cast<double>(rng() % 10));
        break;
      }
      case 3: {
        req.add_commands()->mutable_remove()->add_nodes(id);
        break;
      }
      default: {
        v1::MidpointOp* m = req.add_commands()->mutable_midpoint();
        m->set_a(id);
        m->set_b(id + 1);
        break;
      }
    }
    auto r = c.ApplyCommands(req);
    if (r.ok() && r->committed()) ++*committed;
  }
}

TEST(ReplicaTest, ConvergesUnderConcurrentWriters) {
  ServerProcess server;
  ASSERT_TRUE(server.Start()) << server.log();
  Client c(Connect(server.address()));
  std::string doc = NewChain(c, 40);

  std::atomic<std::uint64_t> callback_changes{0};
  Replica::Options with_callback;
  with_callback.on_event = [&](const ReplicaEvent& e) {
    if (e.kind == ReplicaEvent::Kind::kChange) ++callback_changes;
  };
  Replica::Options with_queue;
  with_queue.queue_events = true;
  Replica a(Connect(server.address(), "viewer-a"), doc, with_callback);
  Replica b(Connect(server.address(), "viewer-b"), doc, with_queue);
  a.Start();
  b.Start();
  ASSERT_TRUE(a.WaitForRevision(0, 10s));
  ASSERT_TRUE(b.WaitForRevision(0, 10s));

  std::atomic<int> committed{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w)
    writers.emplace_back(Write, server.address(), "writer" + std::to_string(w), doc, 80,
                         1234u + w, &committed);
  // A third replica joins in the middle of the writes.
  std::this_thread::sleep_for(50ms);
  Replica late(Connect(server.address(), "viewer-late"), doc);
  late.Start();
  for (std::thread& t : writers) t.join();
  ASSERT_GT(committed.load(), 50);

  Truth truth = ReadTruth(c, doc);
  EXPECT_EQ(truth.revision, static_cast<std::uint64_t>(committed.load()));
  for (Replica* r : {&a, &b, &late}) ASSERT_TRUE(r->WaitForRevision(truth.revision, 30s));
  ExpectEqual(a, truth, "a");
  ExpectEqual(b, truth, "b");
  ExpectEqual(late, truth, "late");
  // Every revision reached the callback of a replica that was there from the start.
  EXPECT_EQ(a.stats().changes, truth.revision);
  EXPECT_EQ(callback_changes.load(), truth.revision);
  std::vector<ReplicaEvent> queued = b.PollEvents();
  std::uint64_t last = 0, changes = 0;
  for (const ReplicaEvent& e : queued) {
    if (e.kind != ReplicaEvent::Kind::kChange) continue;
    EXPECT_EQ(e.revision, last + 1) << "queued changes in order, without holes";
    last = e.revision;
    ++changes;
  }
  EXPECT_EQ(changes, truth.revision);
  EXPECT_TRUE(b.PollEvents().empty());
}

TEST(ReplicaTest, ResyncsAfterFallingBehind) {
  // A tiny server-side queue: a replica that stops reading gets a resync.
  ServerProcess server({"--watch-queue", "4"});
  ASSERT_TRUE(server.Start()) << server.log();
  Client c(Connect(server.address()));
  std::string doc = NewChain(c, 2000);

  std::mutex mu;
  std::condition_variable cv;
  bool release = false;
  Replica::Options stalled;
  stalled.on_event = [&](const ReplicaEvent& e) {
    if (e.kind != ReplicaEvent::Kind::kChange) return;
    std::unique_lock lock(mu);
    cv.wait(lock, [&] { return release; });
  };
  Replica slow(Connect(server.address(), "slow"), doc, stalled);
  slow.Start();
  ASSERT_TRUE(slow.WaitForRevision(0, 10s));
  // Big deltas (2000 nodes moved each) fill the transport's buffers quickly.
  for (int i = 0; i < 200; ++i) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc);
    v1::MoveOp* m = req.add_commands()->mutable_move();
    for (int k = 0; k < 2000; ++k) m->add_nodes(k);
    m->mutable_translation()->set_z(0.5);
    ASSERT_TRUE(c.ApplyCommands(req).ok());
  }
  {
    std::lock_guard lock(mu);
    release = true;
  }
  cv.notify_all();
  Truth truth = ReadTruth(c, doc);
  ASSERT_TRUE(slow.WaitForRevision(truth.revision, 60s));
  ExpectEqual(slow, truth, "slow");
  EXPECT_GE(slow.stats().snapshots, 2u) << "expected a RESYNC snapshot";
  EXPECT_LT(slow.stats().changes, truth.revision) << "some changes came as a snapshot";
}

TEST(ReplicaTest, ReconnectsAfterServerRestartAndResumes) {
  ServerProcess server;
  ASSERT_TRUE(server.Start()) << server.log();
  std::string doc;
  {
    Client c(Connect(server.address()));
    doc = NewChain(c, 10);
  }
  Replica::Options o;
  o.queue_events = true;
  o.initial_backoff = 50ms;
  o.max_backoff = 500ms;
  Replica replica(Connect(server.address(), "follower"), doc, o);
  replica.Start();
  ASSERT_TRUE(replica.WaitForRevision(0, 10s));
  {
    Client c(Connect(server.address()));
    for (int i = 0; i < 3; ++i) {
      v1::ApplyCommandsRequest req;
      req.set_document(doc);
      v1::MoveOp* m = req.add_commands()->mutable_move();
      m->add_nodes(i);
      m->mutable_translation()->set_y(1.0);
      ASSERT_TRUE(c.ApplyCommands(req).ok());
    }
  }
  ASSERT_TRUE(replica.WaitForRevision(3, 10s));

  server.Kill();  // kill -9: acknowledged edits survive
  auto deadline = std::chrono::steady_clock::now() + 10s;
  while (replica.connected() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(replica.connected());
  ASSERT_TRUE(server.Start()) << server.log();

  Client c(Connect(server.address()));
  v1::ApplyCommandsRequest req;
  req.set_document(doc);
  req.add_commands()->mutable_remove()->add_nodes(9);
  auto r = c.ApplyCommands(req);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->revision(), 4u);
  ASSERT_TRUE(replica.WaitForRevision(4, 30s));
  ExpectEqual(replica, ReadTruth(c, doc), "after restart");
  Replica::Stats st = replica.stats();
  EXPECT_GE(st.reconnects, 1u);
  EXPECT_EQ(st.snapshots, 1u) << "resumed from its revision, without a new snapshot";
  EXPECT_EQ(st.changes, 4u);

  bool saw_down = false, saw_up_after = false;
  for (const ReplicaEvent& e : replica.PollEvents()) {
    if (e.kind != ReplicaEvent::Kind::kConnection) continue;
    if (!e.connected) saw_down = true;
    if (e.connected && saw_down) saw_up_after = true;
  }
  EXPECT_TRUE(saw_down);
  EXPECT_TRUE(saw_up_after);
}

TEST(ReplicaTest, UnknownDocumentStopsForGood) {
  ServerProcess server;
  ASSERT_TRUE(server.Start()) << server.log();
  Replica replica(Connect(server.address()), "nosuchdoc");
  replica.Start();
  EXPECT_FALSE(replica.WaitForRevision(0, 10s));
  auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!replica.error() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(replica.error().has_value());
  EXPECT_EQ(replica.error()->code, grpc::StatusCode::NOT_FOUND);
  replica.Stop();
}

TEST(ReplicaTest, StopWhileConnectingReturns) {
  // Nothing listens: Stop() must not hang in the backoff.
  ConnectionOptions o;
  o.address = "127.0.0.1:" + std::to_string(testing::FreePort());
  Replica replica(*Connection::Open(o), "doc");
  replica.Start();
  std::this_thread::sleep_for(300ms);
  auto start = std::chrono::steady_clock::now();
  replica.Stop();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_FALSE(replica.synced());
}

}  // namespace
}  // namespace skeletonlab::client
