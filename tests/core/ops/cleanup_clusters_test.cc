#include "skeletonlab/ops/cleanup_clusters.h"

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
using ops::CleanupClusters;
using ops::CleanupClustersParams;

std::vector<NodeId> RemovedIds(const Edit& e) {
  std::vector<NodeId> out;
  for (const Node& n : e.removed_nodes) out.push_back(n.id);
  return out;
}

// Branching node 0 (radius 1) with an arm along +x crowded near 0 (joints 1,
// 2, 3 at x = 0.3, 0.6, 1.2; joint 4 at 1.5; leaf 5 at 3), an arm along +y
// with a joint 6 at 2 and a leaf 7, and a short arm to the leaf 8 at -0.5.
Skeleton Crowded() {
  return Build({{0, 0, 0, 0, 1.0},
                {1, 0.3, 0, 0, 0.5},
                {2, 0.6, 0, 0, 0.5},
                {3, 1.2, 0, 0, 0.5},
                {4, 1.5, 0, 0, 0.5},
                {5, 3.0, 0, 0, 0.5},
                {6, 0, 2, 0, 0.5},
                {7, 0, 4, 0, 0.5},
                {8, 0, -0.5, 0, 0.2}},
               {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {0, 6}, {6, 7}, {0, 8}});
}

TEST(CleanupClustersTest, RemovesTheJointsCrowdedAroundABranchingNode) {
  Skeleton s = Crowded();
  // Threshold 0.85 x (1 + 0.5) = 1.275: 1, 2 and 3 are crowded, 4 is not.
  StatusOr<OpResult> r = CleanupClusters(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2, 3}));
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{Ln(0, 4)});
  EXPECT_TRUE(r->edit.changed_nodes.empty());
  EXPECT_EQ(r->report.nodes, Ids({0}));
  EXPECT_EQ(r->report.values[0], (std::pair<std::string, double>{"removed_nodes", 3}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(CleanupClustersTest, TheWalkStopsAtTheFirstJointThatIsNotCrowded) {
  Skeleton s = Crowded();
  Node far = s.Get(N(2));
  far.position = Vec3(0.6, 1.5, 0);  // 1.62 from 0: not crowded, so 3 stays too
  s.SetNode(far);
  StatusOr<OpResult> r = CleanupClusters(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(CleanupClustersTest, ArticulationsAreNeverRemoved) {
  Skeleton s = Crowded();
  Node elbow = s.Get(N(2));
  elbow.articulation = true;
  s.SetNode(elbow);
  StatusOr<OpResult> r = CleanupClusters(s, {});
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(after.Get(N(2)).articulation);
}

TEST(CleanupClustersTest, ScaleControlsTheThreshold) {
  Skeleton s = Crowded();
  CleanupClustersParams p;
  p.scale = 0;
  EXPECT_TRUE(CleanupClusters(s, p)->edit.empty());
  p.scale = 0.45;  // 0.675: only 1 and 2
  StatusOr<OpResult> r = CleanupClusters(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2}));
  p.scale = 10;  // every joint of every arm, never a leaf
  r = CleanupClusters(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2, 3, 4, 6}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Degree(N(0)), 3u);
}

TEST(CleanupClustersTest, CyclesKeepTheNodesTheirTopologyNeeds) {
  CleanupClustersParams p;
  p.scale = 100;
  // Lasso: the loop keeps two interior nodes, the tail loses its joint.
  Skeleton lasso = MakeLasso();
  StatusOr<OpResult> r = CleanupClusters(lasso, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(lasso, r->edit, &after));
  EXPECT_EQ(CountLoops(after), 1u);
  EXPECT_EQ(after.NodeCount(), 4u);
  // Theta: the first branch (0-2-1) becomes the link 0-1, the others keep one.
  Skeleton theta = MakeTheta();
  r = CleanupClusters(theta, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(theta, r->edit, &after));
  EXPECT_EQ(CountLoops(after), 2u);
  EXPECT_EQ(after.LinkCount(), 5u);
  EXPECT_EQ(r->report.nodes, Ids({0, 1}));
}

TEST(CleanupClustersTest, RefusesABadScale) {
  for (double bad :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    CleanupClustersParams p;
    p.scale = bad;
    StatusOr<OpResult> r = CleanupClusters(Crowded(), p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_SCALE");
  }
}

TEST(CleanupClustersTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    for (double scale : {0.85, 2.0, 10.0}) {
      CleanupClustersParams p;
      p.scale = scale;
      StatusOr<OpResult> r = CleanupClusters(s, p);
      ASSERT_OK(r);
      EXPECT_TRUE(r->edit.changed_nodes.empty());
      Skeleton after;
      ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after)) << named.name << " " << scale;
      EXPECT_EQ(CountLoops(after), CountLoops(s));
      EXPECT_EQ(CountKinds(after).branching, CountKinds(s).branching);
      EXPECT_EQ(CountKinds(after).leaf, CountKinds(s).leaf);
      EXPECT_EQ(CountKinds(after).articulation, CountKinds(s).articulation);
    }
  }
}

}  // namespace
}  // namespace skeletonlab
