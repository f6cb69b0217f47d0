#include "skeletonlab/ops/check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesh_ops_test_util.h"
#include "testing/fake_surfaces.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab::ops {
namespace {

using namespace skeletonlab::testing;

TEST(CheckTest, CountsAgreeWithTopologyOnEverySkeleton) {
  for (const NamedSkeleton& named : MeshOpsTestSkeletons()) {
    SCOPED_TRACE(named.name);
    const Skeleton& s = named.skeleton;
    StatusOr<CheckReport> r = Check(s, CheckParams{}, nullptr);
    ASSERT_OK(r);
    EXPECT_EQ(r->nodes, s.NodeCount());
    EXPECT_EQ(r->links, s.LinkCount());
    KindCounts k = CountKinds(s);
    EXPECT_EQ(r->kinds.leaf, k.leaf);
    EXPECT_EQ(r->kinds.joint, k.joint);
    EXPECT_EQ(r->kinds.branching, k.branching);
    EXPECT_EQ(r->kinds.articulation, k.articulation);
    BranchCounts b = CountBranches(s);
    EXPECT_EQ(r->branches.leaf_ending, b.leaf_ending);
    EXPECT_EQ(r->branches.internal, b.internal);
    EXPECT_EQ(r->branches.looping, b.looping);
    EXPECT_EQ(r->branches.ring, b.ring);
    EXPECT_EQ(r->components, CountComponents(s));
    EXPECT_EQ(r->loops, CountLoops(s));
    EXPECT_FALSE(r->has_mesh);
    EXPECT_EQ(r->centeredness, -1);
  }
  StatusOr<CheckReport> chain = Check(MakeChain(7), CheckParams{}, nullptr);
  ASSERT_OK(chain);
  EXPECT_NEAR(chain->total_length, 6.0, 1e-12);
}

TEST(CheckTest, SpuriousCandidatesAndLeafBalls) {
  // A trunk 0-1-2-3 along x (radius 0.4), a short twig 1-10 (its end balls
  // meet), a long arm 2-20-21-22 along y whose tip 22 comes back near node 0's
  // ball, and a clean tip 3.
  Skeleton s = Build({{0, 0, 0, 0, 0.4},
                      {1, 1, 0, 0, 0.4},
                      {2, 2, 0, 0, 0.4},
                      {3, 3, 0, 0, 0.4},
                      {10, 1, 0.5, 0, 0.3},
                      {20, 2, 2, 0, 0.2},
                      {21, 0.5, 2, 0, 0.2},
                      {22, 0, 0.5, 0, 0.2}},
                     {{0, 1}, {1, 2}, {2, 3}, {1, 10}, {2, 20}, {20, 21}, {21, 22}});
  StatusOr<CheckReport> r = Check(s, CheckParams{}, nullptr);
  ASSERT_OK(r);
  EXPECT_EQ(r->spurious_branches, (std::vector<Link>{MakeLink(NodeId{1}, NodeId{10})}));
  // Leaf 0 meets 22 (another branch), 10 meets its branching end 1, 22 meets
  // 0; 3 is clear of its branching end 2.
  EXPECT_EQ(r->intersecting_leaves, (std::vector<NodeId>{NodeId{0}, NodeId{10}, NodeId{22}}));

  // A whole component that is one short chain is not a candidate.
  StatusOr<CheckReport> pair =
      Check(Build({{0, 0, 0, 0, 1}, {1, 0.5, 0, 0, 1}}, {{0, 1}}), CheckParams{}, nullptr);
  ASSERT_OK(pair);
  EXPECT_TRUE(pair->spurious_branches.empty());

  CheckParams strict;
  strict.spurious_scale = 0.5;  // 0.5 < 0.5 x 0.7: no longer a candidate
  r = Check(s, strict, nullptr);
  ASSERT_OK(r);
  EXPECT_TRUE(r->spurious_branches.empty());
}

TEST(CheckTest, RadiiAndDuplicates) {
  Skeleton s = Build({{0, 0, 0, 0, 0.0},
                      {1, 1, 0, 0, 0.2},
                      {2, 1, 0, 0, 0.2},
                      {3, 1 + 1e-12, 0, 0, 0.2},
                      {4, 5, 0, 0, 0.0}},
                     {{0, 1}, {1, 2}, {2, 3}, {3, 4}});
  StatusOr<CheckReport> r = Check(s, CheckParams{}, nullptr);
  ASSERT_OK(r);
  EXPECT_EQ(r->zero_radius_nodes, (std::vector<NodeId>{NodeId{0}, NodeId{4}}));
  EXPECT_TRUE(r->non_finite_radius_nodes.empty());
  // Node 3 is 1e-12 away: a duplicate at the default tolerance (1e-9 x 5).
  EXPECT_EQ(r->duplicate_nodes, (std::vector<NodeId>{NodeId{2}, NodeId{3}}));
  CheckParams exact;
  exact.duplicate_tolerance = 0;
  r = Check(s, exact, nullptr);
  ASSERT_OK(r);
  EXPECT_EQ(r->duplicate_nodes, std::vector<NodeId>{NodeId{2}});

  CheckParams bad;
  bad.spurious_scale = -1;
  EXPECT_CODE(Check(s, bad, nullptr), kInvalidArgument);
  bad = CheckParams{};
  bad.duplicate_tolerance = std::nan("");
  EXPECT_CODE(Check(s, bad, nullptr), kInvalidArgument);
}

TEST(CheckTest, WithAMeshOutsideNodesAndCenteredness) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0);
  // A chain on the axis, node 3 off it by 0.5, node 6 outside the cylinder.
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (std::uint64_t i = 0; i < 6; ++i) {
    nodes.push_back({i, i == 3 ? 0.5 : 0.0, 0, 2.0 + i, 0.5});
    if (i > 0) links.push_back({i - 1, i});
  }
  Skeleton centred =
      Build({{0, 0, 0, 2, 0.5}, {1, 0, 0, 3, 0.5}, {2, 0, 0, 4, 0.5}, {3, 0, 0, 5, 0.5}},
            {{0, 1}, {1, 2}, {2, 3}});
  StatusOr<CheckReport> r = Check(centred, CheckParams{}, &cylinder);
  ASSERT_OK(r);
  EXPECT_TRUE(r->has_mesh);
  EXPECT_TRUE(r->mesh_closed);
  EXPECT_TRUE(r->outside_nodes.empty());
  EXPECT_EQ(r->centeredness_nodes, 4u);
  EXPECT_NEAR(r->centeredness, 0.0, 1e-12);

  nodes.push_back({6, 0, 0, 11, 0.5});
  links.push_back({5, 6});
  Skeleton s = Build(nodes, links);
  r = Check(s, CheckParams{}, &cylinder);
  ASSERT_OK(r);
  EXPECT_EQ(r->outside_nodes, std::vector<NodeId>{NodeId{6}});
  // Node 3's section is the 64-gon of the fake cylinder, equivalent radius
  // sqrt(area / pi); the others are centred (their tilted sections are
  // ellipses centred on the axis). Node 6's plane misses the mesh.
  const double area = 0.5 * 64 * 4.0 * std::sin(2 * std::numbers::pi / 64);
  const double expected = 0.5 / std::sqrt(area / std::numbers::pi);
  EXPECT_EQ(r->centeredness_nodes, 6u);
  EXPECT_NEAR(r->max_centeredness, expected, 1e-9);
  EXPECT_NEAR(r->centeredness, expected / 6, 1e-9);

  CheckParams quick;
  quick.centeredness = false;
  r = Check(s, quick, &cylinder);
  ASSERT_OK(r);
  EXPECT_EQ(r->centeredness, -1);
  EXPECT_EQ(r->outside_nodes.size(), 1u);

  // An open mesh: no inside test, but the sections still measure centring.
  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0, /*capped=*/false);
  r = Check(s, CheckParams{}, &open);
  ASSERT_OK(r);
  EXPECT_FALSE(r->mesh_closed);
  EXPECT_TRUE(r->outside_nodes.empty());
  EXPECT_NEAR(r->max_centeredness, expected, 1e-9);
  // Distances to the open tube's wall: 2 on the axis, 1.5 for node 3 (0.5
  // off the axis); node 6 (z = 11) is beyond the open end, whose rim is at
  // distance sqrt(1 + 4) from it. The largest is node 6's.
  EXPECT_TRUE(r->has_mesh);
  EXPECT_EQ(r->farthest_from_surface, NodeId{6});
  EXPECT_NEAR(r->surface_distance_max, std::sqrt(5.0), 1e-2);
  EXPECT_NEAR(r->surface_distance_mean, (5 * 2.0 + 1.5 + std::sqrt(5.0)) / 7, 1e-2);
}

TEST(CheckTest, CenterednessOnlyWhereTheSectionClosesAroundTheNode) {
  // A chain parallel to the cylinder's axis but outside it (3 from the axis,
  // radius 2): every plane cuts the circle of the cylinder, which does not
  // hold the node, so nothing is measured (once it gave 3 / 2 = 1.5 each).
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0);
  Skeleton outside = Build({{0, 3, 0, 3, 0.5}, {1, 3, 0, 5, 0.5}, {2, 3, 0, 7, 0.5}},
                           {{0, 1}, {1, 2}});
  StatusOr<CheckReport> r = Check(outside, CheckParams{}, &cylinder);
  ASSERT_OK(r);
  EXPECT_EQ(r->centeredness_nodes, 0u);
  EXPECT_EQ(r->centeredness, -1);
  EXPECT_EQ(r->outside_nodes.size(), 3u);
  // The same chain inside (1.5 from the axis) is measured at every node.
  Skeleton inside = Build({{0, 1.5, 0, 3, 0.5}, {1, 1.5, 0, 5, 0.5}, {2, 1.5, 0, 7, 0.5}},
                          {{0, 1}, {1, 2}});
  r = Check(inside, CheckParams{}, &cylinder);
  ASSERT_OK(r);
  EXPECT_EQ(r->centeredness_nodes, 3u);
  EXPECT_GT(r->centeredness, 0.5);
}

TEST(CheckTest, SurfaceDistancesNeedAMesh) {
  StatusOr<CheckReport> r = Check(MakeChain(4), CheckParams{}, nullptr);
  ASSERT_OK(r);
  EXPECT_FALSE(r->has_mesh);
  EXPECT_EQ(r->surface_distance_mean, -1);
  EXPECT_EQ(r->surface_distance_max, -1);
  // A mesh but no node: nothing measured, and no division by zero.
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0);
  r = Check(Skeleton(), CheckParams{}, &cylinder);
  ASSERT_OK(r);
  EXPECT_TRUE(r->has_mesh);
  EXPECT_EQ(r->surface_distance_mean, -1);
}

}  // namespace
}  // namespace skeletonlab::ops
