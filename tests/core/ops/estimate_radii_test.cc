#include "skeletonlab/ops/estimate_radii.h"

#include <gtest/gtest.h>

#include "mesh_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/fake_surfaces.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab::ops {
namespace {

using namespace skeletonlab::testing;

TEST(EstimateRadiiTest, RadiusIsTheDistanceToTheSurface) {
  SphereSurface sphere(Vec3(1, 1, 1), 4.0);
  Skeleton s = Build({{0, 1, 1, 1, 0.1}, {1, 2, 1, 1, 0.1}, {2, 1, 1, 3.5, 0.1}}, {{0, 1}, {0, 2}});
  StatusOr<OpResult> r = EstimateRadii(s, EstimateRadiiParams{}, sphere);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_NEAR(after.Get(NodeId{0}).radius, 4.0, 1e-12);
  EXPECT_NEAR(after.Get(NodeId{1}).radius, 3.0, 1e-12);
  EXPECT_NEAR(after.Get(NodeId{2}).radius, 1.5, 1e-12);
  EXPECT_EQ(after.Get(NodeId{1}).position, s.Get(NodeId{1}).position);
  EXPECT_TRUE(r->report.nodes.empty());  // nobody outside
}

TEST(EstimateRadiiTest, CylinderAndSelection) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0);
  Skeleton s =
      Build({{0, 0, 0, 1, 0.1}, {1, 0, 0, 5, 0.1}, {2, 1.5, 0, 5, 0.1}, {3, 0, 0, 9.5, 0.1}},
            {{0, 1}, {1, 2}, {1, 3}});
  EstimateRadiiParams p;
  p.nodes = {NodeId{1}, NodeId{2}, NodeId{3}};
  StatusOr<OpResult> r = EstimateRadii(s, p, cylinder);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(NodeId{0}).radius, 0.1);  // not selected
  EXPECT_NEAR(after.Get(NodeId{1}).radius, 2.0, 1e-12);
  EXPECT_NEAR(after.Get(NodeId{2}).radius, 0.5, 1e-12);
  EXPECT_NEAR(after.Get(NodeId{3}).radius, 0.5, 1e-12);  // the cap is nearer
  EXPECT_EQ(r->edit.changed_nodes.size(), 3u);
}

TEST(EstimateRadiiTest, OutsideNodesAreReportedAndOpenMeshesWork) {
  CylinderSurface cylinder(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0);
  Skeleton s = Build({{0, 0, 0, 5, 0.1}, {1, 5, 0, 5, 0.1}}, {{0, 1}});
  StatusOr<OpResult> r = EstimateRadii(s, EstimateRadiiParams{}, cylinder);
  ASSERT_OK(r);
  EXPECT_EQ(r->report.nodes, std::vector<NodeId>{NodeId{1}});
  EXPECT_NEAR(Applied(s, r->edit).Get(NodeId{1}).radius, 3.0, 1e-12);

  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 10), 2.0, /*capped=*/false);
  r = EstimateRadii(s, EstimateRadiiParams{}, open);
  ASSERT_OK(r);
  EXPECT_TRUE(r->report.nodes.empty());  // no inside test on an open mesh
  EXPECT_NEAR(Applied(s, r->edit).Get(NodeId{0}).radius, 2.0, 1e-12);
}

TEST(EstimateRadiiTest, EveryTestSkeleton) {
  for (const NamedSkeleton& named : MeshOpsTestSkeletons()) {
    SCOPED_TRACE(named.name);
    const Vec3 centre = MeanPosition(named.skeleton) + Vec3(0.1, 0.2, 0.3);
    const double radius = BoundingBoxDiagonal(named.skeleton) + 1.0;
    SphereSurface sphere(centre, radius);
    EstimateRadiiParams every;
    every.protect = Protection::LocksOnly();  // somas too (annotations_test.cc)
    StatusOr<OpResult> r = EstimateRadii(named.skeleton, every, sphere);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(named.skeleton, r->edit, &after));
    after.ForEachNode([&](const Node& n) {
      EXPECT_NEAR(n.radius, radius - (n.position - centre).norm(), 1e-9 * radius);
    });
  }
}

TEST(EstimateRadiiTest, Refusals) {
  SphereSurface sphere(Vec3::Zero(), 5.0);
  Skeleton s = MakeChain(3);
  EstimateRadiiParams p;
  p.nodes = {NodeId{7}};
  Status st = EstimateRadii(s, p, sphere).status();
  EXPECT_EQ(st.code(), StatusCode::kNotFound);
  EXPECT_EQ(st.nodes(), std::vector<NodeId>{NodeId{7}});
  p.nodes = {NodeId{1}, NodeId{1}};
  EXPECT_CODE(EstimateRadii(s, p, sphere), kInvalidArgument);
}

}  // namespace
}  // namespace skeletonlab::ops
