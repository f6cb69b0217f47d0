// Types, tags and locks: the annotation operations, the refusal of explicit
// edits of locked nodes, and how every other operation treats annotations
// (new nodes take their branch's type, automatic operations keep protected
// nodes and say so in the report), each with its undo round trip.
#include <gtest/gtest.h>

#include <algorithm>

#include "node_ops_test_util.h"
#include "skeletonlab/doc/batch.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/add_node.h"
#include "skeletonlab/ops/annotate.h"
#include "skeletonlab/ops/approximate.h"
#include "skeletonlab/ops/common.h"
#include "skeletonlab/ops/copy.h"
#include "skeletonlab/ops/link.h"
#include "skeletonlab/ops/merge.h"
#include "skeletonlab/ops/midpoint.h"
#include "skeletonlab/ops/move.h"
#include "skeletonlab/ops/paste.h"
#include "skeletonlab/ops/prune.h"
#include "skeletonlab/ops/remove_branch.h"
#include "skeletonlab/ops/remove_nodes.h"
#include "skeletonlab/ops/remove_spurious.h"
#include "skeletonlab/ops/resample.h"
#include "skeletonlab/ops/set_radius.h"
#include "skeletonlab/ops/smooth.h"
#include "skeletonlab/ops/transform_all.h"
#include "skeletonlab/ops/estimate_radii.h"
#include "skeletonlab/ops/fix_external.h"
#include "testing/fake_surfaces.h"
#include "testing/real_skeletons.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

// `s` with the nodes `ids` changed by `f` (building test state).
template <typename F>
Skeleton With(Skeleton s, std::initializer_list<std::uint64_t> ids, F f) {
  for (std::uint64_t id : ids) {
    Node n = s.Get(NodeId{id});
    f(n);
    s.SetNode(n);
  }
  return s;
}

Skeleton Typed(Skeleton s, std::uint32_t type) {
  std::vector<Node> nodes;
  s.ForEachNode([&](const Node& n) { nodes.push_back(n); });
  for (Node n : nodes) {
    n.type = type;
    s.SetNode(n);
  }
  return s;
}

// A one-command run as the server does it (RunCommand, doc/batch.h, checks locks).
StatusOr<OpResult> RunOne(const Skeleton& s, BatchCommand c) { return RunCommand(c, s); }

TEST(AnnotateTest, SetTypeTagAndLockChangeOnlyAnnotationsAndUndo) {
  Skeleton s = MakeChain(4);
  StatusOr<OpResult> r = ops::SetType(s, {Ids({1, 2}), kSomaType});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 2u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.type, kSomaType);
  EXPECT_TRUE(r->edit.changed_nodes[0].after.SameGeometry(r->edit.changed_nodes[0].before));
  EXPECT_EQ(r->report.nodes, Ids({1, 2}));
  Skeleton typed;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &typed));

  r = ops::SetTag(typed, {Ids({0, 1}), "uncertain end", true});
  ASSERT_OK(r);
  Skeleton tagged;
  ASSERT_TRUE(ApplyValidateUndo(typed, r->edit, &tagged));
  EXPECT_TRUE(tagged.Get(NodeId{0}).tags.contains("uncertain end"));
  EXPECT_EQ(tagged.Get(NodeId{1}).type, kSomaType);  // the type stays
  // Tagging again changes nothing; untag removes it from those that have it.
  r = ops::SetTag(tagged, {Ids({0, 1}), "uncertain end", true});
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.empty());
  r = ops::SetTag(tagged, {Ids({1, 3}), "uncertain end", false});
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, Ids({1}));
  ASSERT_TRUE(ApplyValidateUndo(tagged, r->edit));

  r = ops::SetLock(tagged, {Ids({2}), true});
  ASSERT_OK(r);
  Skeleton locked;
  ASSERT_TRUE(ApplyValidateUndo(tagged, r->edit, &locked));
  EXPECT_TRUE(locked.Get(NodeId{2}).locked);
  // Annotations of a locked node may change; unlock is allowed.
  ASSERT_OK(RunOne(locked, [](const Skeleton& k) { return ops::SetTag(k, {Ids({2}), "ok", true}); }));
  ASSERT_OK(RunOne(locked, [](const Skeleton& k) { return ops::SetLock(k, {Ids({2}), false}); }));
}

TEST(AnnotateTest, RefusesBadTagsUnknownNodesAndTooManyTags) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(ops::SetTag(s, {Ids({0}), "", true}), kInvalidArgument);
  EXPECT_EQ(ops::SetTag(s, {Ids({0}), " padded", true}).status().reason(), "BAD_TAG");
  EXPECT_EQ(ops::SetTag(s, {Ids({0}), "a\nb", true}).status().reason(), "BAD_TAG");
  EXPECT_EQ(ops::SetTag(s, {Ids({0}), std::string(65, 'x'), true}).status().reason(), "BAD_TAG");
  EXPECT_EQ(ops::SetTag(s, {Ids({0}), "\xff", true}).status().reason(), "BAD_TAG");
  EXPECT_CODE(ops::SetType(s, {Ids({7}), 2}), kNotFound);
  EXPECT_CODE(ops::SetLock(s, {{}, true}), kInvalidArgument);
  Skeleton full = With(s, {1}, [](Node& n) {
    for (std::size_t i = 0; i < kMaxTagsPerNode; ++i) n.tags.insert("t" + std::to_string(i));
  });
  StatusOr<OpResult> r = ops::SetTag(full, {Ids({0, 1}), "one more", true});
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "TOO_MANY_TAGS");
  EXPECT_EQ(r.status().nodes(), Ids({1}));
}

TEST(LockTest, ExplicitEditsOfALockedNodeAreRefusedNamingIt) {
  Skeleton s = With(MakeChain(5), {2, 3}, [](Node& n) { n.locked = true; });
  auto refused = [&](BatchCommand c) {
    StatusOr<OpResult> r = RunOne(s, c);
    EXPECT_CODE(r, kFailedPrecondition);
    EXPECT_EQ(r.status().reason(), "NODE_LOCKED");
    return r.ok() ? std::vector<NodeId>{} : r.status().nodes();
  };
  EXPECT_EQ(refused([](const Skeleton& k) {
              return ops::Move(k, {Ids({1, 2, 3}), Vec3(0, 1, 0)}, nullptr);
            }),
            Ids({2, 3}));
  EXPECT_EQ(refused([](const Skeleton& k) {
              ops::SetRadiusParams p;
              p.nodes = Ids({3});
              p.value = 2;
              return ops::SetRadius(k, p);
            }),
            Ids({3}));
  EXPECT_EQ(refused([](const Skeleton& k) {
              ops::RemoveNodesParams p;
              p.nodes = Ids({2});
              return ops::RemoveNodes(k, p);
            }),
            Ids({2}));
  EXPECT_EQ(refused([](const Skeleton& k) {
              return ops::Merge(k, {NodeId{0}, NodeId{2}, ops::MergePosition::kMidpoint});
            }),
            Ids({2}));
  // Links to a locked node may change: it stays where it is.
  ASSERT_OK(RunOne(s, [](const Skeleton& k) { return ops::LinkNodes(k, {NodeId{0}, NodeId{2}}); }));
  ASSERT_OK(RunOne(s, [](const Skeleton& k) { return ops::Midpoint(k, {NodeId{2}, NodeId{3}}); }));
}

TEST(LockTest, TransformAllIsRefusedWhileANodeIsLockedAndWorksInABatchThatUnlocks) {
  Skeleton s = With(MakeHuman(), {3}, [](Node& n) { n.locked = true; });
  ops::TransformAllParams t;
  t.translation = Vec3(1, 2, 3);
  BatchCommand transform = [t](const Skeleton& k) { return ops::TransformAll(k, t); };
  StatusOr<OpResult> r = RunOne(s, transform);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NODE_LOCKED");
  EXPECT_EQ(r.status().nodes(), Ids({3}));
  Skeleton working = s;
  std::vector<BatchCommand> batch{
      [](const Skeleton& k) { return ops::SetLock(k, {Ids({3}), false}); }, transform,
      [](const Skeleton& k) { return ops::SetLock(k, {Ids({3}), true}); }};
  StatusOr<BatchResult> b = RunBatch(&working, batch);
  ASSERT_OK(b);
  EXPECT_TRUE(working.Get(NodeId{3}).locked);
  EXPECT_EQ(working.Get(NodeId{3}).position, s.Get(NodeId{3}).position + Vec3(1, 2, 3));
  ASSERT_TRUE(ApplyValidateUndo(s, b->edit));
}

TEST(ProtectionTest, ResampleAndApproximateKeepProtectedNodesAndTheBranchType) {
  // A dendrite (type 3) with a locked node and a soma sample in its interior.
  Skeleton s = With(Typed(MakeChain(12), 3), {4}, [](Node& n) { n.locked = true; });
  s = With(s, {8}, [](Node& n) { n.type = kSomaType; });
  ops::ResampleParams rp;
  rp.count = 30;
  StatusOr<OpResult> r = ops::Resample(s, rp);
  ASSERT_OK(r);
  EXPECT_EQ(r->report.kept, Ids({4, 8}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(NodeId{4}), s.Get(NodeId{4}));
  EXPECT_EQ(after.Get(NodeId{8}), s.Get(NodeId{8}));
  after.ForEachNode([&](const Node& n) {
    if (n.id != NodeId{8}) EXPECT_EQ(n.type, 3u) << ToString(n);
  });

  ops::ApproximateParams ap;
  ap.tolerance = 1.0;
  r = ops::Approximate(s, ap);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(after.Contains(NodeId{4}) && after.Contains(NodeId{8}));
  EXPECT_EQ(after.NodeCount(), 4u);  // the ends and the two protected nodes
  // protect_types empty: only the lock counts.
  ap.protect = Protection::LocksOnly();
  r = ops::Approximate(s, ap);
  ASSERT_OK(r);
  EXPECT_EQ(r->report.kept, Ids({4}));
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_FALSE(after.Contains(NodeId{8}));
}

TEST(ProtectionTest, SmoothLeavesProtectedNodesWhereTheyAre) {
  Skeleton s = MakeRandomTree(60, 7);
  std::vector<NodeId> joints;
  s.ForEachNode([&](const Node& n) {
    if (s.Degree(n.id) == 2) joints.push_back(n.id);
  });
  ASSERT_GE(joints.size(), 2u);
  Node soma = s.Get(joints[0]);
  soma.type = kSomaType;
  s.SetNode(soma);
  Node lock = s.Get(joints[1]);
  lock.locked = true;
  s.SetNode(lock);
  StatusOr<OpResult> r = ops::Smooth(s, {});
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(soma.id), soma);
  EXPECT_EQ(after.Get(lock.id), lock);
  EXPECT_EQ(r->report.kept, ops::SortedUnique({soma.id, lock.id}));
}

TEST(ProtectionTest, RemoveSpuriousKeepsABranchWithASomaUnlessTold) {
  // Star arms of one node each: every arm's end ball meets the centre's.
  Skeleton s = With(MakeStar(4, 1), {2}, [](Node& n) { n.type = kSomaType; });
  ops::RemoveSpuriousParams p;
  p.scale = 2.0;
  StatusOr<OpResult> r = ops::RemoveSpurious(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(after.Contains(NodeId{2}));
  EXPECT_EQ(after.Get(NodeId{2}), s.Get(NodeId{2}));
  EXPECT_EQ(r->report.kept, Ids({2}));
  ops::RemoveSpuriousParams none = p;
  none.protect = Protection::LocksOnly();
  r = ops::RemoveSpurious(s, none);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(r->report.kept.empty());
}

TEST(ProtectionTest, RemoveBranchMergesIntoAProtectedEndAndRefusesOtherwise) {
  Skeleton theta = With(MakeTheta(), {1}, [](Node& n) { n.type = kSomaType; });
  ops::RemoveBranchParams p;
  p.branch = L(0, 2);  // 0-2-1, internal: merge-midpoint would move the soma
  StatusOr<OpResult> r = ops::RemoveBranch(theta, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(theta, r->edit, &after));
  ASSERT_TRUE(after.Contains(NodeId{1}));
  EXPECT_TRUE(after.Get(NodeId{1}).SameGeometry(theta.Get(NodeId{1})));
  EXPECT_EQ(after.Get(NodeId{1}).type, kSomaType);
  EXPECT_EQ(r->report.kept, Ids({1}));
  Skeleton both = With(theta, {0}, [](Node& n) { n.locked = true; });
  r = ops::RemoveBranch(both, p);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NODE_LOCKED");

  Skeleton star = With(MakeStar(3, 2), {2}, [](Node& n) { n.type = kSomaType; });
  ops::PruneParams prune;
  prune.branch = L(1, 2);
  r = ops::Prune(star, prune);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NODE_PROTECTED");
  EXPECT_EQ(r.status().nodes(), Ids({2}));
  prune.protect = Protection::LocksOnly();
  ASSERT_OK(ops::Prune(star, prune));
}

TEST(ProtectionTest, MeshOperationsLeaveProtectedNodesAsTheyAre) {
  Skeleton s = With(MakeChain(5), {1}, [](Node& n) { n.type = kSomaType; });
  s = With(s, {3}, [](Node& n) { n.locked = true; });
  SphereSurface sphere(Vec3(2, 0, 0), 1.5);  // nodes 0 and 4 lie outside
  StatusOr<OpResult> r = ops::EstimateRadii(s, {}, sphere);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(r->report.kept, Ids({1, 3}));
  EXPECT_EQ(after.Get(NodeId{1}), s.Get(NodeId{1}));
  EXPECT_EQ(after.Get(NodeId{3}), s.Get(NodeId{3}));
  EXPECT_NE(after.Get(NodeId{2}).radius, s.Get(NodeId{2}).radius);

  Skeleton outside = With(s, {4}, [](Node& n) { n.locked = true; });
  r = ops::FixExternal(outside, {}, sphere);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(outside, r->edit, &after));
  EXPECT_EQ(r->report.kept, Ids({4}));  // locked and outside: stays, reported
  EXPECT_EQ(r->report.nodes, Ids({0}));
  EXPECT_EQ(after.Get(NodeId{4}), outside.Get(NodeId{4}));
}

TEST(NewNodeTypeTest, CreatedNodesTakeTheirBranchType) {
  Skeleton s = With(Typed(MakeChain(4), 3), {0}, [](Node& n) { n.type = kSomaType; });
  StatusOr<OpResult> r = ops::Midpoint(s, {NodeId{0}, NodeId{1}});  // soma - dendrite
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.added_nodes.size(), 1u);
  EXPECT_EQ(r->edit.added_nodes[0].type, 3u);
  r = ops::Midpoint(s, {NodeId{1}, NodeId{2}});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_nodes[0].type, 3u);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit));

  ops::AddNodeParams add;
  add.anchor = NodeId{3};
  add.position = Vec3(9, 0, 0);
  r = ops::AddNode(s, add);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_nodes[0].type, 3u);

  // merge keeps a's type, or b's when a has none, and gains b's tags.
  Skeleton m = With(MakeTwoComponents(), {10}, [](Node& n) {
    n.type = 2;
    n.tags = TagSet{"synapse"};
  });
  r = ops::Merge(m, {NodeId{0}, NodeId{10}, ops::MergePosition::kKeepA});
  ASSERT_OK(r);
  Skeleton merged;
  ASSERT_TRUE(ApplyValidateUndo(m, r->edit, &merged));
  EXPECT_EQ(merged.Get(NodeId{0}).type, 2u);
  EXPECT_TRUE(merged.Get(NodeId{0}).tags.contains("synapse"));
}

TEST(NewNodeTypeTest, PasteCopiesTypesTagsAndLocks) {
  Skeleton s = With(MakeChain(3), {1}, [](Node& n) {
    n.type = 4;
    n.tags = TagSet{"apical", "checked"};
    n.locked = true;
  });
  StatusOr<ops::Clipboard> clip = ops::Copy(s, {Ids({0, 1, 2}), NodeId{0}});
  ASSERT_OK(clip);
  ops::PasteParams p;
  p.clipboard = *clip;
  p.destination = NodeId{2};
  StatusOr<OpResult> r = ops::Paste(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  std::size_t copies = 0;
  for (const Node& n : r->edit.added_nodes)
    if (n.type == 4u && n.locked && n.tags == TagSet{"apical", "checked"}) ++copies;
  EXPECT_EQ(copies, 1u);
}

// The real neuron of tests/data (NeuroM's Neuron.swc): a three-sample soma
// (type 1), an axon (2) and dendrites (3, 4).
class NeuronTest : public ::testing::Test {
 protected:
  void SetUp() override {
    neuron_ = LoadTestSkeleton("neuron.swc").skeleton;
    neuron_.ForEachNode([&](const Node& n) {
      if (n.type == kSomaType) soma_.push_back(n);
    });
    std::sort(soma_.begin(), soma_.end(), [](const Node& x, const Node& y) { return x.id < y.id; });
    ASSERT_EQ(soma_.size(), 3u);
  }
  // Every soma sample is there, unchanged; every other node kept its type.
  void ExpectSomaKept(const Skeleton& after) {
    for (const Node& n : soma_) {
      ASSERT_TRUE(after.Contains(n.id)) << ToString(n);
      EXPECT_EQ(after.Get(n.id), n);
    }
    after.ForEachNode([&](const Node& n) {
      if (const Node* before = neuron_.Find(n.id)) EXPECT_EQ(n.type, before->type) << ToString(n);
      EXPECT_LE(n.type, 4u);
    });
  }
  Skeleton neuron_;
  std::vector<Node> soma_;
};

TEST_F(NeuronTest, RemoveSpuriousAndApproximateKeepTheSoma) {
  ops::RemoveSpuriousParams rs;
  rs.scale = 3.0;  // generous: the soma's branches are candidates
  StatusOr<OpResult> r = ops::RemoveSpurious(neuron_, rs);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(neuron_, r->edit, &after));
  ExpectSomaKept(after);

  ops::ApproximateParams ap;
  ap.tolerance = 5.0;
  r = ops::Approximate(neuron_, ap);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(neuron_, r->edit, &after));
  EXPECT_LT(after.NodeCount(), neuron_.NodeCount());
  ExpectSomaKept(after);

  ops::ResampleParams rp;
  rp.mode = ops::ResampleMode::kPercentage;
  rp.percentage = 40;
  r = ops::Resample(neuron_, rp);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(neuron_, r->edit, &after));
  ExpectSomaKept(after);
  // New nodes belong to a neurite, never to the soma.
  for (const Node& n : r->edit.added_nodes) EXPECT_GE(n.type, 2u) << ToString(n);
}

}  // namespace
}  // namespace skeletonlab
