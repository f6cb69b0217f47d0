#include "skeletonlab/ops/slide.h"

#include <gtest/gtest.h>

#include <limits>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::Slide;
using ops::SlideParams;

// Joint 3 between node 5 at the origin and node 1 at x = 10: t = 0 is node 1.
Skeleton Bent() {
  return Build({{5, 0, 0, 0, 0.5}, {3, 4, 4, 0, 0.3, true}, {1, 10, 0, 0, 0.5}}, {{5, 3}, {3, 1}});
}

TEST(SlideTest, TZeroIsTheNeighbourWithTheSmallerId) {
  Skeleton s = Bent();
  StatusOr<OpResult> r = Slide(s, {NodeId{3}, 0.0});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after, MakeNode(3, Vec3(10, 0, 0), 0.3, true));
  r = Slide(s, {NodeId{3}, 1.0});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(0, 0, 0));
  r = Slide(s, {NodeId{3}, 0.25});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(7.5, 0, 0));
  EXPECT_TRUE(r->edit.added_links.empty());
  EXPECT_TRUE(r->edit.removed_links.empty());
  EXPECT_EQ(r->report.nodes, Ids({3}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(SlideTest, MidpointOfAChainJoint) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Slide(s, {NodeId{1}, 0.5});
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.empty());  // already at the midpoint
  r = Slide(s, {NodeId{1}, 0.75});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(1.5, 0, 0));
}

TEST(SlideTest, RefusesNodesThatAreNotJoints) {
  Skeleton s = MakeHuman();
  for (std::uint64_t id : {0, 2, 10}) {  // a leaf and two branching nodes
    StatusOr<OpResult> r = Slide(s, {NodeId{id}, 0.5});
    EXPECT_CODE(r, kFailedPrecondition);
    EXPECT_EQ(r.status().reason(), "NOT_A_JOINT");
    EXPECT_EQ(r.status().nodes(), Ids({id}));
  }
  Skeleton single = Build({{0, 0, 0, 0, 1}}, {});
  EXPECT_CODE(Slide(single, {NodeId{0}, 0.5}), kFailedPrecondition);
}

TEST(SlideTest, RefusesTOutsideTheUnitInterval) {
  Skeleton s = MakeChain(3);
  for (double t : {-0.01, 1.01, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    StatusOr<OpResult> r = Slide(s, {NodeId{1}, t});
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().nodes(), Ids({1}));
  }
}

TEST(SlideTest, RefusesAnUnknownNode) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Slide(s, {NodeId{8}, 0.5});
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({8}));
}

TEST(SlideTest, ApplyValidateUndoOnEveryJointOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    s.ForEachNode([&](const Node& n) {
      if (KindOf(s, n.id) != NodeKind::kJoint) return;
      for (double t : {0.0, 0.37, 1.0}) {
        StatusOr<OpResult> r = Slide(s, {n.id, t});
        ASSERT_OK(r);
        EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name << " " << ToString(n.id);
      }
    });
  }
}

}  // namespace
}  // namespace skeletonlab
