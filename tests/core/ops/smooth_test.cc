#include "skeletonlab/ops/smooth.h"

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
using ops::Smooth;
using ops::SmoothParams;

// A chain 0..4 shaped like a roof: y = 0, 1, 2, 1, 0 at x = 0..4.
Skeleton Roof() {
  return Build(
      {{0, 0, 0, 0, 1}, {1, 1, 1, 0, 1}, {2, 2, 2, 0, 5}, {3, 3, 1, 0, 1}, {4, 4, 0, 0, 1}},
      {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
}

SmoothParams Once(double strength = 0.5) {
  SmoothParams p;
  p.iterations = 1;
  p.strength = strength;
  return p;
}

TEST(SmoothTest, OneIterationMovesTheJointsTowardTheirNeighbours) {
  Skeleton s = Roof();
  StatusOr<OpResult> r = Smooth(s, Once());
  ASSERT_OK(r);
  // Node 2: 2 + 0.5 (1 - 2) = 1.5; nodes 1 and 3 already sit at their
  // neighbours' mean.
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.id, N(2));
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(2, 1.5, 0));
  EXPECT_EQ(r->edit.changed_nodes[0].after.radius, 5);  // radii untouched by default
  EXPECT_TRUE(r->edit.added_links.empty());
  EXPECT_TRUE(r->edit.removed_links.empty());
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  EXPECT_EQ(r->report.values[1], (std::pair<std::string, double>{"moved_nodes", 1}));
  EXPECT_EQ(r->report.values[2], (std::pair<std::string, double>{"max_shift", 0.5}));
}

TEST(SmoothTest, RadiiOnRequest) {
  Skeleton s = Roof();
  SmoothParams p = Once();
  p.radii = true;
  StatusOr<OpResult> r = Smooth(s, p);
  ASSERT_OK(r);
  // Radii 1, 1, 5, 1, 1: node 2 -> 5 + 0.5 (1 - 5) = 3, nodes 1 and 3 -> 1 +
  // 0.5 (3 - 1) = 2.
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(N(2)).radius, 3);
  EXPECT_EQ(after.Get(N(1)).radius, 2);
  EXPECT_EQ(after.Get(N(3)).radius, 2);
  EXPECT_EQ(after.Get(N(0)).radius, 1);
}

TEST(SmoothTest, EndsAndArticulationsStay) {
  Skeleton s = Roof();
  Node peak = s.Get(N(2));
  peak.articulation = true;
  s.SetNode(peak);
  SmoothParams p;
  p.iterations = 20;
  StatusOr<OpResult> r = Smooth(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(N(0)).position, Vec3(0, 0, 0));
  EXPECT_EQ(after.Get(N(2)).position, Vec3(2, 2, 0));
  EXPECT_EQ(after.Get(N(4)).position, Vec3(4, 0, 0));
  // 1 and 3 were already at their neighbours' mean: nothing moved at all.
  EXPECT_TRUE(r->edit.empty());
}

// Regression (docs/architecture.md, "The original tool's defects"): smoothing
// did nothing when any branch had fewer than 3 nodes.
TEST(SmoothTest, ShortBranchesDoNotStopTheOthers) {
  // Branching node 0 with a one-link arm 0-1, another 0-2, and a bent arm 0-3-4.
  Skeleton s =
      Build({{0, 0, 0, 0, 1}, {1, -1, 0, 0, 1}, {2, 0, -1, 0, 1}, {3, 1, 1, 0, 1}, {4, 2, 0, 0, 1}},
            {{0, 1}, {0, 2}, {0, 3}, {3, 4}});
  StatusOr<OpResult> r = Smooth(s, Once(1.0));
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(1, 0, 0));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(SmoothTest, RingsHaveNoEndsAndShrinkEvenly) {
  Skeleton s = MakeRing(8);
  StatusOr<OpResult> r = Smooth(s, Once());
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.changed_nodes.size(), 8u);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  // Every node moves halfway to its neighbours' mean, cos 45deg times its own
  // position: it scales by (1 + cos 45deg) / 2.
  const double factor = 0.5 + 0.5 * std::cos(M_PI / 4);
  after.ForEachNode([&](const Node& n) {
    EXPECT_NEAR(n.position.norm(), factor * s.Get(n.id).position.norm(), 1e-12);
  });
}

TEST(SmoothTest, OnlyTheListedBranches) {
  Skeleton s = MakeStar(3, 3);
  // Bend every arm's middle node.
  for (std::uint64_t id : {2, 5, 8}) {
    Node n = s.Get(N(id));
    n.position.z() += 1;
    s.SetNode(n);
  }
  SmoothParams p = Once();
  p.branches = {Ln(4, 5)};
  StatusOr<OpResult> r = Smooth(s, p);
  ASSERT_OK(r);
  for (const NodeChange& c : r->edit.changed_nodes)
    EXPECT_TRUE(c.after.id == N(4) || c.after.id == N(5)) << ToString(c.after.id);
  EXPECT_FALSE(r->edit.changed_nodes.empty());
  EXPECT_EQ(r->report.branches, std::vector<Link>{Ln(0, 4)});
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(SmoothTest, RefusesMalformedParameters) {
  Skeleton s = Roof();
  for (int bad : {0, -1, ops::kMaxSmoothIterations + 1}) {
    SmoothParams p;
    p.iterations = bad;
    StatusOr<OpResult> r = Smooth(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_ITERATIONS");
  }
  for (double bad : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    SmoothParams p;
    p.strength = bad;
    StatusOr<OpResult> r = Smooth(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_STRENGTH");
  }
  SmoothParams p;
  p.branches = {Ln(1, 3)};
  StatusOr<OpResult> r = Smooth(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({1, 3}));
}

TEST(SmoothTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    for (bool radii : {false, true}) {
      SmoothParams p;
      p.iterations = 5;
      p.radii = radii;
      StatusOr<OpResult> r = Smooth(s, p);
      ASSERT_OK(r);
      EXPECT_TRUE(r->edit.added_links.empty() && r->edit.removed_links.empty());
      Skeleton after;
      ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after)) << named.name;
      // Ends and articulations never move.
      for (const NodeChange& c : r->edit.changed_nodes) {
        EXPECT_EQ(s.Degree(c.before.id), 2u) << named.name << " " << ToString(c.before.id);
        EXPECT_FALSE(c.before.articulation);
      }
    }
  }
}

}  // namespace
}  // namespace skeletonlab
