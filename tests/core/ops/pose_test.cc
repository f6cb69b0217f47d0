#include "skeletonlab/ops/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "branch_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::Pose;
using ops::PoseParams;
using ops::RotationSpec;

PoseParams QuarterTurn(std::uint64_t node) {
  PoseParams p;
  p.node = N(node);
  p.rotation = RotationSpec::AxisAngle(Vec3::UnitZ(), M_PI / 2);
  return p;
}

TEST(PoseTest, ALeafSwingsAboutTheNearestArticulation) {
  Skeleton s = MakeHuman();  // left arm 2 (0,5) - 3 (-1,5) - 4* (-2,5) - 5 (-3,5)
  StatusOr<OpResult> r = Pose(s, QuarterTurn(5));
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.id, N(5));
  EXPECT_TRUE(Near(r->edit.changed_nodes[0].after.position, Vec3(-2, 4, 0), 1e-12));
  EXPECT_EQ(r->edit.changed_nodes[0].after.radius, 0.2);
  EXPECT_EQ(r->report.nodes, Ids({4}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(PoseTest, AnArticulationSwingsEverythingBeyondThePreviousPivot) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = Pose(s, QuarterTurn(4));  // no articulation before: about 2
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, Ids({2}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(Near(after.Get(N(3)).position, Vec3(0, 4, 0), 1e-12));
  EXPECT_TRUE(Near(after.Get(N(4)).position, Vec3(0, 3, 0), 1e-12));
  EXPECT_TRUE(Near(after.Get(N(5)).position, Vec3(0, 2, 0), 1e-12));
  EXPECT_EQ(after.Get(N(2)).position, s.Get(N(2)).position);
  EXPECT_TRUE(after.Get(N(4)).articulation);
  EXPECT_EQ(r->report.values[0], (std::pair<std::string, double>{"moved_nodes", 3}));
}

TEST(PoseTest, APivotBetweenTwoArticulations) {
  // An arm 0 (branching) - 1* - 2* - 3 (leaf), plus two more arms at 0.
  Skeleton s = Build({{0, 0, 0, 0, 1},
                      {1, 1, 0, 0, 1, true},
                      {2, 2, 0, 0, 1, true},
                      {3, 3, 0, 0, 1},
                      {4, 0, 1, 0, 1},
                      {5, 0, -1, 0, 1}},
                     {{0, 1}, {1, 2}, {2, 3}, {0, 4}, {0, 5}});
  StatusOr<OpResult> r = Pose(s, QuarterTurn(2));  // about 1: moves 2 and 3
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, Ids({1}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(Near(after.Get(N(2)).position, Vec3(1, 1, 0), 1e-12));
  EXPECT_TRUE(Near(after.Get(N(3)).position, Vec3(1, 2, 0), 1e-12));
  EXPECT_EQ(after.Get(N(1)).position, Vec3(1, 0, 0));
}

TEST(PoseTest, ALeafWithoutArticulationsSwingsTheWholeBranch) {
  Skeleton s = MakeHuman();  // head: 2 (0,5) - 1 (0,6) - 0 (0,7)
  StatusOr<OpResult> r = Pose(s, QuarterTurn(0));
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, Ids({2}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(Near(after.Get(N(1)).position, Vec3(-1, 5, 0), 1e-12));
  EXPECT_TRUE(Near(after.Get(N(0)).position, Vec3(-2, 5, 0), 1e-12));
}

TEST(PoseTest, AChainRotatesAboutItsOtherEnd) {
  Skeleton s = MakeChain(5);
  StatusOr<OpResult> r = Pose(s, QuarterTurn(4));
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, Ids({0}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(Near(after.Get(N(4)).position, Vec3(0, 4, 0), 1e-12));
  r = Pose(s, QuarterTurn(0));
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, Ids({4}));
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(Near(after.Get(N(0)).position, Vec3(4, -4, 0), 1e-12));
  // An articulation of a chain has no fixed side.
  Node mid = s.Get(N(2));
  mid.articulation = true;
  s.SetNode(mid);
  StatusOr<OpResult> bad = Pose(s, QuarterTurn(2));
  EXPECT_CODE(bad, kFailedPrecondition);
  EXPECT_EQ(bad.status().reason(), "NO_BRANCHING_END");
  EXPECT_EQ(bad.status().nodes(), Ids({0, 4}));
}

TEST(PoseTest, TheMotionIsRigid) {
  Skeleton s = MakeHuman();
  PoseParams p;
  p.node = N(16);  // right foot, about the knee 15
  p.rotation = RotationSpec::Quaternion(0.3, -0.5, 0.7, 0.1);
  StatusOr<OpResult> r = Pose(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  p.node = N(15);  // the knee, about the pelvis 10
  r = Pose(s, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  const std::vector<NodeId> leg = Ids({10, 14, 15, 16});
  for (NodeId a : leg)
    for (NodeId b : leg)
      EXPECT_NEAR((after.Get(a).position - after.Get(b).position).norm(),
                  (s.Get(a).position - s.Get(b).position).norm(), 1e-12);
  EXPECT_EQ(after.Get(N(10)).position, s.Get(N(10)).position);
}

TEST(PoseTest, RefusesNodesThatAreNotArticulationsOrLeaves) {
  Skeleton s = MakeHuman();
  for (std::uint64_t id : {3, 2}) {  // a plain joint, a branching node
    StatusOr<OpResult> r = Pose(s, QuarterTurn(id));
    EXPECT_CODE(r, kFailedPrecondition);
    EXPECT_EQ(r.status().reason(), "NOT_ARTICULATION_OR_LEAF");
    EXPECT_EQ(r.status().nodes(), Ids({id}));
  }
  StatusOr<OpResult> r = Pose(Build({{0, 0, 0, 0, 1}}, {}), QuarterTurn(0));
  EXPECT_CODE(r, kFailedPrecondition);
  r = Pose(s, QuarterTurn(77));
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({77}));
}

TEST(PoseTest, RefusesArticulationsOfBranchesWithoutALeaf) {
  Skeleton s = MakeTheta();
  Node n = s.Get(N(3));
  n.articulation = true;
  s.SetNode(n);
  StatusOr<OpResult> r = Pose(s, QuarterTurn(3));
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NOT_LEAF_ENDING");
  EXPECT_EQ(r.status().nodes(), Ids({0, 1}));
}

TEST(PoseTest, RefusesMalformedRotations) {
  Skeleton s = MakeHuman();
  PoseParams p;
  p.node = N(5);
  p.rotation = RotationSpec::Quaternion(0, 0, 0, 0);
  StatusOr<OpResult> r = Pose(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "ZERO_QUATERNION");
  p.rotation = RotationSpec::AxisAngle(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), 1);
  EXPECT_CODE(Pose(s, p), kInvalidArgument);
}

TEST(PoseTest, ApplyValidateUndoOnEveryLeafAndArticulation) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    std::size_t tried = 0;
    for (NodeId id : s.SortedIds()) {
      std::size_t degree = s.Degree(id);
      if (!(degree == 1 || (degree == 2 && s.Get(id).articulation))) continue;
      PoseParams p;
      p.node = id;
      p.rotation = RotationSpec::AxisAngle(Vec3(1, 2, 3), 0.7);
      StatusOr<OpResult> r = Pose(s, p);
      ASSERT_OK(r);
      EXPECT_TRUE(r->edit.added_links.empty() && r->edit.removed_links.empty());
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name << " " << ToString(id);
      if (++tried == 30) break;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
