#include "skeletonlab/ops/align_to_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "mesh_ops_test_util.h"
#include "testing/fake_surfaces.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab::ops {
namespace {

using namespace skeletonlab::testing;

// Distance from p to the line through a with unit direction u.
double FromLine(const Vec3& p, const Vec3& a, const Vec3& u) {
  Vec3 w = p - a;
  return (w - w.dot(u) * u).norm();
}

TEST(AlignToMeshTest, ChainLandsOnATiltedCylinderAxis) {
  // The mesh: a tube of radius 1 from a to b (length 12), tilted.
  const Vec3 a(1, -2, 0.5), b = a + 12 * Vec3(1, 2, 2).normalized();
  const Vec3 axis = (b - a).normalized();
  CylinderSurface cylinder(a, b, 1.0);
  // The skeleton: a straight chain far away, along y, length 5, radius 0.25,
  // with a small bend so that it is not perfectly degenerate.
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (std::uint64_t i = 0; i <= 10; ++i) {
    nodes.push_back({i, 40.0 + 0.01 * (i % 2), -7.0 + 0.5 * i, 3.0, 0.25});
    if (i > 0) links.push_back({i - 1, i});
  }
  Skeleton s = Build(nodes, links);
  StatusOr<OpResult> r = AlignToMesh(s, AlignToMeshParams{}, cylinder);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  // Extent: the chain with its end balls (5 + 2 x 0.25) spans the tube's length.
  double scale = 12.0 / 5.5;
  double lo = INFINITY, hi = -INFINITY;
  after.ForEachNode([&](const Node& n) {
    EXPECT_LT(FromLine(n.position, a, axis), 0.05) << ToString(n);
    EXPECT_TRUE(cylinder.IsInside(n.position)) << ToString(n);
    EXPECT_NEAR(n.radius, 0.25 * scale, 0.02);
    lo = std::min(lo, (n.position - a).dot(axis));
    hi = std::max(hi, (n.position - a).dot(axis));
  });
  EXPECT_NEAR(hi - lo, 5.0 * scale, 0.05 * scale);
  EXPECT_NEAR(0.5 * (lo + hi), 6.0, 0.05);  // centred on the tube
  ASSERT_EQ(r->report.values[0].first, "scale");
  EXPECT_NEAR(r->report.values[0].second, scale, 0.02);
}

TEST(AlignToMeshTest, StarInASphereIsCentredAndScaled) {
  SphereSurface sphere(Vec3(5, 5, 5), 2.0);
  Skeleton s = MakeStar(3, 3);
  StatusOr<OpResult> r = AlignToMesh(s, AlignToMeshParams{}, sphere);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  // Centroids match, so the asymmetric star's longest arm may reach past the
  // sphere; most of it is inside.
  std::size_t inside = 0;
  after.ForEachNode([&](const Node& n) { inside += sphere.IsInside(n.position); });
  EXPECT_GE(inside, after.NodeCount() * 2 / 3);
  // Shape is kept: distances scale uniformly.
  double d0 = (s.Get(NodeId{1}).position - s.Get(NodeId{9}).position).norm();
  double d1 = (after.Get(NodeId{1}).position - after.Get(NodeId{9}).position).norm();
  double e0 = (s.Get(NodeId{0}).position - s.Get(NodeId{4}).position).norm();
  double e1 = (after.Get(NodeId{0}).position - after.Get(NodeId{4}).position).norm();
  EXPECT_NEAR(d1 / d0, e1 / e0, 1e-9);
}

TEST(AlignToMeshTest, EveryTestSkeletonValidates) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0);
  for (const NamedSkeleton& named : MeshOpsTestSkeletons()) {
    SCOPED_TRACE(named.name);
    StatusOr<OpResult> r = AlignToMesh(named.skeleton, AlignToMeshParams{}, cylinder);
    ASSERT_OK(r);
    EXPECT_TRUE(ApplyValidateUndo(named.skeleton, r->edit));
  }
}

TEST(AlignToMeshTest, Refusals) {
  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0, /*capped=*/false);
  Status st = AlignToMesh(MakeChain(4), AlignToMeshParams{}, open).status();
  EXPECT_EQ(st.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(st.reason(), "MESH_NOT_CLOSED");
  SphereSurface sphere(Vec3::Zero(), 1.0);
  st = AlignToMesh(Skeleton{}, AlignToMeshParams{}, sphere).status();
  EXPECT_EQ(st.reason(), "EMPTY_SKELETON");
}

}  // namespace
}  // namespace skeletonlab::ops
