// DocumentMirror on hand-made snapshots and changes: kinds and their counts
// follow the deltas, slots are reused, only what changed is marked dirty,
// stale changes are ignored, annotations (type, tags, lock) and their counts
// follow the deltas, and branches are walked as docs/architecture.md
// ("Vocabulary") defines them.
#include "client/desktop/model/document_mirror.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

namespace skeletonlab::desktop {
namespace {

client::ReplicaNode N(double x, double r = 0.1, bool articulation = false) {
  client::ReplicaNode n;
  n.x = x;
  n.radius = r;
  n.articulation = articulation;
  return n;
}

// A Y: 0 branching, arms 0-1-2, 0-3-4, 0-5; node 1 is an articulation.
client::ReplicaData Y() {
  client::ReplicaData d;
  d.id = "doc";
  d.revision = 3;
  d.has_snapshot = true;
  d.nodes = {{0, N(0)}, {1, N(1, 0.1, true)}, {2, N(2)}, {3, N(-1)}, {4, N(-2)}, {5, N(0, 0.2)}};
  auto link = [&](std::uint64_t a, std::uint64_t b) {
    d.adjacency[a].push_back(b);
    d.adjacency[b].push_back(a);
    ++d.link_count;
  };
  for (auto& [id, n] : d.nodes) d.adjacency[id];
  link(0, 1);
  link(1, 2);
  link(0, 3);
  link(3, 4);
  link(0, 5);
  return d;
}

TEST(DocumentMirrorTest, SnapshotGivesKindsAndCounts) {
  DocumentMirror m;
  m.Reset(Y());
  EXPECT_EQ(m.node_count(), 6u);
  EXPECT_EQ(m.link_count(), 5u);
  EXPECT_EQ(m.Kind(0), NodeKind::kBranching);
  EXPECT_EQ(m.Kind(1), NodeKind::kArticulation);
  EXPECT_EQ(m.Kind(3), NodeKind::kJoint);
  EXPECT_EQ(m.Kind(2), NodeKind::kLeaf);
  EXPECT_EQ(m.kinds().leaf, 3u);
  EXPECT_EQ(m.kinds().joint, 2u);  // articulations are joints too
  EXPECT_EQ(m.kinds().articulation, 1u);
  EXPECT_EQ(m.kinds().branching, 1u);
  DocumentMirror::Dirty d = m.TakeDirty();
  EXPECT_TRUE(d.all);
  EXPECT_TRUE(m.TakeDirty().nodes.empty());
}

TEST(DocumentMirrorTest, ChangesFollowTheDeltaAndMarkOnlyWhatChanged) {
  DocumentMirror m;
  m.Reset(Y());
  m.TakeDirty();
  // Remove leaf 5: node 0 becomes a joint (two links left).
  client::ReplicaEvent e;
  e.kind = client::ReplicaEvent::Kind::kChange;
  e.revision = 4;
  e.removed_links = {{0, 5}};
  e.removed_nodes = {5};
  const std::uint32_t freed = *m.SlotOf(5);
  ASSERT_TRUE(m.Apply(e));
  EXPECT_EQ(m.revision(), 4u);
  EXPECT_FALSE(m.Has(5));
  EXPECT_EQ(m.Kind(0), NodeKind::kJoint);
  EXPECT_EQ(m.kinds().branching, 0u);
  EXPECT_EQ(m.link_count(), 4u);
  DocumentMirror::Dirty d = m.TakeDirty();
  EXPECT_FALSE(d.all);
  // Slot of 5 (freed) and of 0 (kind changed) only.
  EXPECT_EQ(d.nodes.size(), 2u);
  EXPECT_TRUE(d.link_count_changed);
  EXPECT_LT(m.records()[freed].kind, 0);

  // Add node 6 linked to 2: it reuses the freed slot; 2 becomes a joint.
  client::ReplicaEvent add;
  add.kind = client::ReplicaEvent::Kind::kChange;
  add.revision = 5;
  add.added_nodes = {{6, N(3)}};
  add.added_links = {{2, 6}};
  ASSERT_TRUE(m.Apply(add));
  EXPECT_EQ(*m.SlotOf(6), freed);
  EXPECT_EQ(m.Kind(6), NodeKind::kLeaf);
  EXPECT_EQ(m.Kind(2), NodeKind::kJoint);
  EXPECT_EQ(m.records().size(), 6u);  // no growth

  // A changed node: position and flag.
  client::ReplicaEvent change;
  change.kind = client::ReplicaEvent::Kind::kChange;
  change.revision = 6;
  change.changed_nodes = {{1, N(1.5, 0.3, false)}};
  ASSERT_TRUE(m.Apply(change));
  EXPECT_FLOAT_EQ(m.Node(1).x, 1.5f);
  EXPECT_FLOAT_EQ(m.Node(1).radius, 0.3f);
  EXPECT_EQ(m.Kind(1), NodeKind::kJoint);
  EXPECT_EQ(m.kinds().articulation, 0u);

  // A change the mirror already holds is ignored.
  EXPECT_FALSE(m.Apply(change));
  EXPECT_FALSE(m.inconsistent());
}

client::ReplicaNode Annotated(double x, std::uint32_t type, std::vector<std::string> tags,
                              bool locked) {
  client::ReplicaNode n = N(x);
  n.type = type;
  n.tags = std::move(tags);
  n.locked = locked;
  return n;
}

TEST(DocumentMirrorTest, AnnotationsAndTheirCountsFollowTheDeltas) {
  // The Y with a soma at 0, an axon arm 1-2, a dendrite arm 3-4 and 5
  // untyped; 2 and 4 tagged "ends", 4 also "uncertain"; 0 locked.
  client::ReplicaData d = Y();
  d.nodes[0] = Annotated(0, 1, {}, true);
  d.nodes[1] = Annotated(1, 2, {}, false);
  d.nodes[1].articulation = true;
  d.nodes[2] = Annotated(2, 2, {"ends"}, false);
  d.nodes[3] = Annotated(-1, 3, {}, false);
  d.nodes[4] = Annotated(-2, 3, {"uncertain", "ends"}, false);
  DocumentMirror m;
  m.Reset(d);
  EXPECT_EQ(m.Type(0), 1u);
  EXPECT_EQ(m.Type(5), 0u);
  EXPECT_TRUE(m.Locked(0));
  EXPECT_FALSE(m.Locked(1));
  EXPECT_EQ(m.Tags(4), (std::vector<std::string>{"ends", "uncertain"}));  // sorted
  EXPECT_TRUE(m.Tags(5).empty());
  EXPECT_EQ(m.type_counts(),
            (std::map<std::uint32_t, std::uint64_t>{{0, 1}, {1, 1}, {2, 2}, {3, 2}}));
  EXPECT_EQ(m.tag_counts(), (std::map<std::string, std::uint64_t>{{"ends", 2}, {"uncertain", 1}}));
  EXPECT_EQ(m.locked_count(), 1u);
  EXPECT_EQ(m.NodesWithTag("ends"), (std::vector<std::uint64_t>{2, 4}));
  EXPECT_EQ(m.LockedNodes(), (std::vector<std::uint64_t>{0}));
  // What the renderer uploads.
  EXPECT_FLOAT_EQ(m.records()[*m.SlotOf(0)].type, 1.0f);
  EXPECT_FLOAT_EQ(m.records()[*m.SlotOf(0)].locked, 1.0f);
  EXPECT_FLOAT_EQ(m.records()[*m.SlotOf(4)].locked, 0.0f);
  m.TakeDirty();

  // Retype 5 as an apical dendrite and lock it, untag 4, unlock 0: only
  // those slots are dirty, the counts follow.
  client::ReplicaEvent e;
  e.kind = client::ReplicaEvent::Kind::kChange;
  e.revision = 4;
  client::ReplicaNode five = Annotated(0, 4, {}, true);
  five.radius = 0.2;
  e.changed_nodes = {
      {5, five}, {4, Annotated(-2, 3, {"ends"}, false)}, {0, Annotated(0, 1, {}, false)}};
  ASSERT_TRUE(m.Apply(e));
  EXPECT_EQ(m.type_counts(),
            (std::map<std::uint32_t, std::uint64_t>{{1, 1}, {2, 2}, {3, 2}, {4, 1}}));
  EXPECT_EQ(m.tag_counts(), (std::map<std::string, std::uint64_t>{{"ends", 2}}));
  EXPECT_EQ(m.LockedNodes(), (std::vector<std::uint64_t>{5}));
  EXPECT_EQ(m.Kind(0), NodeKind::kBranching);  // the kinds are untouched
  DocumentMirror::Dirty dirty = m.TakeDirty();
  std::vector<std::uint32_t> slots = dirty.nodes;
  std::sort(slots.begin(), slots.end());
  std::vector<std::uint32_t> expected = {*m.SlotOf(0), *m.SlotOf(4), *m.SlotOf(5)};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(slots, expected);
  EXPECT_FLOAT_EQ(m.records()[*m.SlotOf(5)].type, 4.0f);
  EXPECT_FLOAT_EQ(m.records()[*m.SlotOf(5)].locked, 1.0f);

  // Removing a tagged, locked node and adding one of a custom type into its
  // slot: nothing of the removed node is left in the counts or the slot.
  client::ReplicaEvent r;
  r.kind = client::ReplicaEvent::Kind::kChange;
  r.revision = 5;
  r.removed_links = {{0, 5}};
  r.removed_nodes = {5};
  r.added_nodes = {{6, Annotated(3, 9, {"new"}, false)}};
  r.added_links = {{2, 6}};
  ASSERT_TRUE(m.Apply(r));
  EXPECT_EQ(m.locked_count(), 0u);
  EXPECT_TRUE(m.LockedNodes().empty());
  EXPECT_EQ(m.type_counts(),
            (std::map<std::uint32_t, std::uint64_t>{{1, 1}, {2, 2}, {3, 2}, {9, 1}}));
  EXPECT_EQ(m.tag_counts(), (std::map<std::string, std::uint64_t>{{"ends", 2}, {"new", 1}}));
  EXPECT_EQ(m.Type(6), 9u);
  EXPECT_FALSE(m.Locked(6));
  EXPECT_FALSE(m.Locked(5));
  EXPECT_EQ(m.Type(5), 0u);

  // A snapshot replaces every annotation.
  m.Reset(Y());
  EXPECT_EQ(m.type_counts(), (std::map<std::uint32_t, std::uint64_t>{{0, 6}}));
  EXPECT_TRUE(m.tag_counts().empty());
  EXPECT_EQ(m.locked_count(), 0u);
}

TEST(DocumentMirrorTest, TypeNamesComeFromTheApi) {
  EXPECT_EQ(TypeName(0), "undefined");
  EXPECT_EQ(TypeName(1), "soma");
  EXPECT_EQ(TypeName(3), "basal dendrite");
  EXPECT_EQ(TypeName(6), "end point");
  EXPECT_EQ(TypeName(7), "type 7");
  EXPECT_EQ(TypeName(4000000000u), "type 4000000000");
}

TEST(DocumentMirrorTest, DeltaThatDoesNotFitMarksInconsistent) {
  DocumentMirror m;
  m.Reset(Y());
  client::ReplicaEvent e;
  e.kind = client::ReplicaEvent::Kind::kChange;
  e.revision = 4;
  e.added_nodes = {{2, N(9)}};  // already there
  m.Apply(e);
  EXPECT_TRUE(m.inconsistent());
}

TEST(DocumentMirrorTest, BranchesAreMaximalChainsOfJoints) {
  DocumentMirror m;
  m.Reset(Y());
  // Through the articulation: 0-1-2 is one branch (articulations are joints).
  auto b = m.Branch({2, 1});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->nodes, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(b->links.size(), 2u);
  EXPECT_FALSE(b->ring);
  EXPECT_FALSE(m.Branch({2, 4}));  // not a link

  // A ring of four joints.
  client::ReplicaData ring;
  ring.has_snapshot = true;
  for (std::uint64_t i = 0; i < 4; ++i) ring.nodes[i] = N(double(i));
  for (std::uint64_t i = 0; i < 4; ++i) {
    ring.adjacency[i].push_back((i + 1) % 4);
    ring.adjacency[(i + 1) % 4].push_back(i);
  }
  ring.link_count = 4;
  m.Reset(ring);
  auto r = m.Branch({1, 2});
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ring);
  EXPECT_EQ(r->nodes.size(), 4u);
  EXPECT_EQ(r->links.size(), 4u);

  // A looping branch: 0 branching with a loop 0-1-2-0 and a leaf 3.
  client::ReplicaData loop;
  loop.has_snapshot = true;
  for (std::uint64_t i = 0; i < 4; ++i) loop.nodes[i] = N(double(i));
  auto link = [&](std::uint64_t a, std::uint64_t b) {
    loop.adjacency[a].push_back(b);
    loop.adjacency[b].push_back(a);
    ++loop.link_count;
  };
  link(0, 1);
  link(1, 2);
  link(2, 0);
  link(0, 3);
  m.Reset(loop);
  auto l = m.Branch({1, 2});
  ASSERT_TRUE(l);
  EXPECT_TRUE(l->looping);
  EXPECT_EQ(l->links.size(), 3u);
  EXPECT_EQ(l->nodes.size(), 3u);
  auto leaf = m.Branch({0, 3});
  ASSERT_TRUE(leaf);
  EXPECT_EQ(leaf->nodes, (std::vector<std::uint64_t>{0, 3}));
}

TEST(DocumentMirrorTest, LinkRemovalKeepsTheLinkArrayDense) {
  DocumentMirror m;
  m.Reset(Y());
  m.TakeDirty();
  client::ReplicaEvent e;
  e.kind = client::ReplicaEvent::Kind::kChange;
  e.revision = 4;
  e.removed_links = {{0, 1}};
  e.added_links = {{2, 3}};
  ASSERT_TRUE(m.Apply(e));
  EXPECT_EQ(m.link_count(), 5u);
  for (std::size_t i = 0; i < m.link_count(); ++i) {
    const auto& slots = m.link_slots()[i];
    const LinkPair& ids = m.link_ids()[i];
    EXPECT_EQ(m.slot_ids()[slots[0]], ids.first);
    EXPECT_EQ(m.slot_ids()[slots[1]], ids.second);
  }
  EXPECT_FALSE(m.Linked(0, 1));
  EXPECT_TRUE(m.Linked(3, 2));
  EXPECT_FALSE(m.TakeDirty().links.empty());
}

}  // namespace
}  // namespace skeletonlab::desktop
