#include "skeletonlab/ops/articulation.h"

#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::ArticulationParams;
using ops::SetArticulation;

TEST(ArticulationTest, MarksJoints) {
  Skeleton s = MakeChain(4);
  StatusOr<OpResult> r = SetArticulation(s, {Ids({1, 2}), true});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 2u);
  EXPECT_EQ(r->edit.changed_nodes[0].before, MakeNode(1, Vec3(1, 0, 0), 0.25, false));
  EXPECT_EQ(r->edit.changed_nodes[0].after, MakeNode(1, Vec3(1, 0, 0), 0.25, true));
  EXPECT_EQ(r->edit.changed_nodes[1].after, MakeNode(2, Vec3(2, 0, 0), 0.25, true));
  EXPECT_EQ(r->edit.size(), 2u);
  EXPECT_EQ(r->report.nodes, Ids({1, 2}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(ArticulationTest, UnmarksAnyNodeAndLeavesUnchangedNodesOut) {
  Skeleton s = MakeHuman();  // articulations 4, 7, 12, 15
  StatusOr<OpResult> r = SetArticulation(s, {Ids({4, 0, 2, 7}), false});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 2u);
  EXPECT_EQ(r->edit.changed_nodes[0].before.id, NodeId{4});
  EXPECT_EQ(r->edit.changed_nodes[1].before.id, NodeId{7});
  EXPECT_EQ(r->report.nodes, Ids({4, 7}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountKinds(after).articulation, 2u);
  StatusOr<OpResult> again = SetArticulation(s, {Ids({12, 15}), true});
  ASSERT_OK(again);
  EXPECT_TRUE(again->edit.empty());
}

TEST(ArticulationTest, RefusesToMarkNodesThatAreNotJointsNamingThemAll) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = SetArticulation(s, {Ids({1, 0, 9, 2}), true});
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NOT_A_JOINT");
  EXPECT_EQ(r.status().nodes(), Ids({0, 2}));  // a leaf and a branching node
  Skeleton single = Build({{0, 0, 0, 0, 1}}, {});
  EXPECT_CODE(SetArticulation(single, {Ids({0}), true}), kFailedPrecondition);
}

TEST(ArticulationTest, RefusesBadNodeLists) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(SetArticulation(s, {{}, true}), kInvalidArgument);
  EXPECT_CODE(SetArticulation(s, {Ids({1, 1}), true}), kInvalidArgument);
  StatusOr<OpResult> r = SetArticulation(s, {Ids({1, 3}), false});
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({3}));
}

// Regression (docs/architecture.md, "The original tool's defects"):
// articulation toggles were not undoable in the original tool.
TEST(ArticulationTest, ApplyValidateUndoOfTogglesOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::vector<NodeId> joints;
    s.ForEachNode([&](const Node& n) {
      if (KindOf(s, n.id) == NodeKind::kJoint) joints.push_back(n.id);
    });
    if (joints.empty()) continue;
    StatusOr<OpResult> on = SetArticulation(s, {joints, true});
    ASSERT_OK(on);
    Skeleton marked;
    ASSERT_TRUE(ApplyValidateUndo(s, on->edit, &marked)) << named.name;
    EXPECT_EQ(CountKinds(marked).articulation, joints.size());
    StatusOr<OpResult> off = SetArticulation(marked, {joints, false});
    ASSERT_OK(off);
    Skeleton cleared;
    ASSERT_TRUE(ApplyValidateUndo(marked, off->edit, &cleared)) << named.name;
    EXPECT_EQ(CountKinds(cleared).articulation, 0u);
  }
}

}  // namespace
}  // namespace skeletonlab
