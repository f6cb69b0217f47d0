#include "skeletonlab/ops/approximate.h"

#include <gtest/gtest.h>

#include <limits>

#include "branch_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::Approximate;
using ops::ApproximateMethod;
using ops::ApproximateParams;

std::vector<NodeId> RemovedIds(const Edit& e) {
  std::vector<NodeId> out;
  for (const Node& n : e.removed_nodes) out.push_back(n.id);
  return out;
}

// A chain 0..4 shaped like a roof with its peak at 2 (height 2), all radii r.
Skeleton Roof(double r) {
  return Build(
      {{0, 0, 0, 0, r}, {1, 1, 1, 0, r}, {2, 2, 2, 0, r}, {3, 3, 1, 0, r}, {4, 4, 0, 0, r}},
      {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
}

TEST(ApproximateTest, DouglasPeuckerKeepsASubsetOfTheOriginalNodes) {
  Skeleton s = Roof(1.0);  // default tolerance 0.5 x mean radius = 0.5
  StatusOr<OpResult> r = Approximate(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 3}));
  EXPECT_EQ(r->edit.added_links, (std::vector<Link>{Ln(0, 2), Ln(2, 4)}));
  EXPECT_TRUE(r->edit.changed_nodes.empty());
  EXPECT_TRUE(r->edit.added_nodes.empty());
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  EXPECT_EQ(r->report.values[1], (std::pair<std::string, double>{"nodes_before", 5}));
  EXPECT_EQ(r->report.values[2], (std::pair<std::string, double>{"nodes_after", 3}));
}

TEST(ApproximateTest, DefaultToleranceFollowsTheRadii) {
  // Radius 5: tolerance 2.5 exceeds the peak's deviation of 2.
  StatusOr<OpResult> r = Approximate(Roof(5.0), {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2, 3}));
  // Radius 3.9: tolerance 1.95 keeps the peak.
  r = Approximate(Roof(3.9), {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 3}));
  // Zero radii: 1% of the length (0.057) keeps the peak; 1 and 3 lie exactly on
  // the chords.
  r = Approximate(Roof(0.0), {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 3}));
}

TEST(ApproximateTest, ExplicitTolerance) {
  Skeleton s = Roof(1.0);
  ApproximateParams p;
  p.tolerance = 2.5;
  StatusOr<OpResult> r = Approximate(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2, 3}));
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{Ln(0, 4)});
  p.tolerance = 0;
  r = Approximate(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 3}));  // exactly on the chords
}

// Regression (docs/architecture.md, "The original tool's defects"):
// Douglas-Peucker crashed on a straight branch.
TEST(ApproximateTest, StraightBranchKeepsItsEnds) {
  Skeleton s = MakeChain(9);
  StatusOr<OpResult> r = Approximate(s, {});
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 2u);
  EXPECT_TRUE(after.HasLink(N(0), N(8)));
}

TEST(ApproximateTest, ArticulationsAreAlwaysKept) {
  Skeleton s = MakeHuman();  // the straight left arm 2-3-4*-5
  ApproximateParams p;
  p.branches = {Ln(2, 3)};
  p.tolerance = 100;
  StatusOr<OpResult> r = Approximate(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({3}));
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{Ln(2, 4)});
  EXPECT_EQ(r->report.branches, std::vector<Link>{Ln(2, 3)});
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(ApproximateTest, CyclesKeepTheNodesTheirTopologyNeeds) {
  ApproximateParams p;
  p.tolerance = 1e6;
  // A ring keeps its anchor and two more nodes.
  Skeleton ring = MakeRing(8);
  StatusOr<OpResult> r = Approximate(ring, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(ring, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 3u);
  EXPECT_TRUE(after.Contains(N(0)));
  EXPECT_TRUE(after.Contains(N(4)));  // the farthest from the anchor goes first
  // A looping branch keeps two interior nodes.
  Skeleton lasso = MakeLasso();
  r = Approximate(lasso, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(lasso, r->edit, &after));
  EXPECT_EQ(CountLoops(after), 1u);
  // 0 with 1 and 2 (the farthest, then the first of a tie), and the leaf 5 of
  // the straight tail (4 goes).
  EXPECT_EQ(after.NodeCount(), 4u);
  EXPECT_TRUE(after.Contains(N(1)));
  EXPECT_TRUE(after.Contains(N(2)));
  EXPECT_TRUE(after.HasLink(N(0), N(5)));
}

TEST(ApproximateTest, InternalBranchesNeverDuplicateALink) {
  ApproximateParams p;
  p.tolerance = 1e6;
  Skeleton theta = MakeTheta();
  StatusOr<OpResult> r = Approximate(theta, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(theta, r->edit, &after));
  // The first branch (0-2-1) becomes the link 0-1; each other keeps one node.
  EXPECT_TRUE(after.HasLink(N(0), N(1)));
  EXPECT_EQ(after.LinkCount(), 5u);
  EXPECT_EQ(CountLoops(after), 2u);
}

TEST(ApproximateTest, RadiusDistanceDropsNodesInsideTheLastKeptBall) {
  Skeleton s = Build({{0, 0, 0, 0, 0.25},
                      {1, 0.3, 0, 0, 0.25},
                      {2, 0.6, 0, 0, 0.25},
                      {3, 1.0, 0, 0, 0.25},
                      {4, 2.0, 0, 0, 0.25},
                      {5, 3.0, 0, 0, 0.25}},
                     {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}});
  ApproximateParams p;
  p.method = ApproximateMethod::kRadiusDistance;
  StatusOr<OpResult> r = Approximate(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 3}));
  EXPECT_EQ(r->edit.added_links, (std::vector<Link>{Ln(0, 2), Ln(2, 4)}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  p.scale = 0;
  EXPECT_TRUE(Approximate(s, p)->edit.empty());
}

TEST(ApproximateTest, RefusesMalformedParameters) {
  Skeleton s = Roof(1);
  ApproximateParams p;
  for (double bad :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    p.tolerance = bad;
    StatusOr<OpResult> r = Approximate(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_TOLERANCE");
  }
  p.tolerance.reset();
  p.method = ApproximateMethod::kRadiusDistance;
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    p.scale = bad;
    StatusOr<OpResult> r = Approximate(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_SCALE");
  }
  p.scale = 1;
  p.branches = {Ln(0, 2)};
  StatusOr<OpResult> r = Approximate(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({0, 2}));
}

TEST(ApproximateTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    for (ApproximateMethod method :
         {ApproximateMethod::kDouglasPeucker, ApproximateMethod::kRadiusDistance}) {
      for (double strength : {0.5, 1.0, 3.0}) {
        ApproximateParams p;
        p.method = method;
        if (method == ApproximateMethod::kDouglasPeucker)
          p.tolerance = strength * MeanRadius(s);
        else
          p.scale = strength;
        StatusOr<OpResult> r = Approximate(s, p);
        ASSERT_OK(r);
        // A subset: nothing added, nothing moved.
        EXPECT_TRUE(r->edit.added_nodes.empty());
        EXPECT_TRUE(r->edit.changed_nodes.empty());
        Skeleton after;
        ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after)) << named.name;
        EXPECT_EQ(CountLoops(after), CountLoops(s)) << named.name;
        EXPECT_EQ(CountKinds(after).articulation, CountKinds(s).articulation);
      }
    }
  }
}

}  // namespace
}  // namespace skeletonlab
