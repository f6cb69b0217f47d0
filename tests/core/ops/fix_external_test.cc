#include "skeletonlab/ops/fix_external.h"

#include <gtest/gtest.h>

#include "mesh_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/fake_surfaces.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab::ops {
namespace {

using namespace skeletonlab::testing;

TEST(FixExternalTest, MovesAlongTheNormalByDistancePlusEpsilon) {
  SphereSurface sphere(Vec3(1, 2, 3), 2.0);
  // 0 inside, 1 and 2 outside.
  Skeleton s = Build({{0, 1, 2, 3, 0.5}, {1, 1, 2, 7, 0.5}, {2, -3, 2, 3, 0.5}}, {{0, 1}, {0, 2}});
  FixExternalParams p;
  p.epsilon = 0.01;
  StatusOr<OpResult> r = FixExternal(s, p, sphere);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  // N - (d + eps) n lands eps inside the closest point, on the same radius.
  EXPECT_TRUE(after.Get(NodeId{1}).position.isApprox(Vec3(1, 2, 3 + 2 - 0.01), 1e-12));
  EXPECT_TRUE(after.Get(NodeId{2}).position.isApprox(Vec3(1 - 2 + 0.01, 2, 3), 1e-12));
  EXPECT_EQ(after.Get(NodeId{0}), s.Get(NodeId{0}));
  EXPECT_EQ(after.Get(NodeId{1}).radius, 0.5);  // radii are left alone
  EXPECT_EQ(r->report.nodes, (std::vector<NodeId>{NodeId{1}, NodeId{2}}));
  EXPECT_EQ(r->edit.changed_nodes.size(), 2u);
}

TEST(FixExternalTest, DefaultEpsilonIsRelativeToTheMesh) {
  for (double scale : {1e-3, 1.0, 1e4}) {
    SphereSurface sphere(Vec3::Zero(), scale);
    Skeleton s = Build({{0, 0, 0, 3 * scale, 0.1 * scale}}, {});
    StatusOr<OpResult> r = FixExternal(s, FixExternalParams{}, sphere);
    ASSERT_OK(r);
    Skeleton after = Applied(s, r->edit);
    double diagonal = (sphere.BoundsMax() - sphere.BoundsMin()).norm();
    EXPECT_NEAR(after.Get(NodeId{0}).position.z(), scale - 1e-3 * diagonal, 1e-9 * scale);
  }
}

TEST(FixExternalTest, NoNodeOutsideAfterwardsOnACappedCylinder) {
  // Nodes beyond the caps, beyond the rims (where the closest point is on an
  // edge of the solid), and beside the tube.
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 4), 1.0);
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  std::uint64_t id = 0;
  for (double z : {-0.5, 0.2, 2.0, 3.9, 4.7})
    for (double x : {0.0, 0.8, 1.3, 2.5}) {
      nodes.push_back({id, x, 0.3 * x, z, 0.1});
      if (id > 0) links.push_back({id - 1, id});
      ++id;
    }
  Skeleton s = Build(nodes, links);
  StatusOr<OpResult> r = FixExternal(s, FixExternalParams{}, cylinder);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  after.ForEachNode(
      [&](const Node& n) { EXPECT_TRUE(cylinder.IsInside(n.position)) << ToString(n); });
  // Nodes already inside did not move.
  s.ForEachNode([&](const Node& n) {
    if (cylinder.IsInside(n.position)) {
      EXPECT_EQ(after.Get(n.id), n);
    }
  });
  EXPECT_GT(r->report.nodes.size(), 0u);
}

TEST(FixExternalTest, EveryTestSkeletonEndsInside) {
  for (const NamedSkeleton& named : MeshOpsTestSkeletons()) {
    SCOPED_TRACE(named.name);
    const Skeleton& s = named.skeleton;
    // A sphere around the skeleton's centre, too small to hold all of it.
    SphereSurface sphere(MeanPosition(s) + Vec3(0.01, 0.02, 0.03),
                         std::max(0.35 * BoundingBoxDiagonal(s), 0.5));
    StatusOr<OpResult> r = FixExternal(s, FixExternalParams{}, sphere);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    after.ForEachNode([&](const Node& n) { EXPECT_TRUE(sphere.IsInside(n.position)); });
  }
}

TEST(FixExternalTest, Refusals) {
  Skeleton s = MakeChain(3);
  CylinderSurface open(Vec3(0, 0, 0), Vec3(3, 0, 0), 1.0, /*capped=*/false);
  Status st = FixExternal(s, FixExternalParams{}, open).status();
  EXPECT_EQ(st.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(st.reason(), "MESH_NOT_CLOSED");
  SphereSurface sphere(Vec3::Zero(), 1.0);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    FixExternalParams p;
    p.epsilon = bad;
    EXPECT_CODE(FixExternal(s, p, sphere), kInvalidArgument);
  }
  // Nothing outside: an empty edit.
  StatusOr<OpResult> r = FixExternal(s, FixExternalParams{}, SphereSurface(Vec3(1, 0, 0), 5.0));
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.empty());
  EXPECT_TRUE(r->report.nodes.empty());
}

}  // namespace
}  // namespace skeletonlab::ops
