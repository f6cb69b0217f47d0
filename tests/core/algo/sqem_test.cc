#include "skeletonlab/algo/sqem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace skeletonlab::algo {
namespace {

using Eigen::Vector3d;

// Tangent planes of the sphere (c, r) at n points spread over it.
std::vector<OrientedPlane> SpherePlanes(const Vector3d& c, double r, int n) {
  std::vector<OrientedPlane> out;
  for (int i = 0; i < n; ++i) {
    double z = -1 + (2.0 * i + 1) / n, phi = i * std::numbers::pi * (3 - std::sqrt(5.0));
    Vector3d u(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    out.push_back({c + r * u, u});
  }
  return out;
}

// Tangent planes of a tube of radius r around the z axis, on the circle z = h.
std::vector<OrientedPlane> TubePlanes(double r, double h, int n) {
  std::vector<OrientedPlane> out;
  for (int i = 0; i < n; ++i) {
    double t = 2 * std::numbers::pi * i / n;
    Vector3d u(std::cos(t), std::sin(t), 0);
    out.push_back({Vector3d(0, 0, h) + r * u, u});
  }
  return out;
}

TEST(SqemTest, FreeCentreRecoversASphere) {
  std::vector<OrientedPlane> planes = SpherePlanes(Vector3d(1, -2, 3), 2.5, 30);
  std::vector<Vector3d> free = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  std::optional<Sphere> s = FitSphereToPlanes(planes, Vector3d(0, 0, 0), free);
  ASSERT_TRUE(s);
  EXPECT_NEAR((s->center - Vector3d(1, -2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR(s->radius, 2.5, 1e-12);
}

TEST(SqemTest, TubeRadiusDoesNotCollapse) {
  // The tube's planes leave the axial position free: the centre stays at the
  // origin's height, and the radius is the tube's (never 0).
  std::vector<OrientedPlane> planes = TubePlanes(1.5, 4.0, 24);
  std::vector<Vector3d> free = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  std::optional<Sphere> s = FitSphereToPlanes(planes, Vector3d(0.3, 0.2, 7.0), free);
  ASSERT_TRUE(s);
  EXPECT_NEAR((s->center - Vector3d(0, 0, 7)).norm(), 0, 1e-12);
  EXPECT_NEAR(s->radius, 1.5, 1e-12);
  // Confined to the plane z = 4 through an off-centre origin.
  std::vector<Vector3d> in_plane = {Vector3d::UnitX(), Vector3d::UnitY()};
  s = FitSphereToPlanes(planes, Vector3d(0.5, -0.4, 4.0), in_plane);
  ASSERT_TRUE(s);
  EXPECT_NEAR((s->center - Vector3d(0, 0, 4)).norm(), 0, 1e-12);
  EXPECT_NEAR(s->radius, 1.5, 1e-12);
}

TEST(SqemTest, UndeterminedOrNegativeIsNoAnswer) {
  // Parallel planes facing the same way: the radius is not determined.
  std::vector<OrientedPlane> planes = {{Vector3d(0, 0, 1), Vector3d::UnitZ()},
                                       {Vector3d(1, 0, 1), Vector3d::UnitZ()},
                                       {Vector3d(0, 1, 1), Vector3d::UnitZ()}};
  std::vector<Vector3d> free = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  EXPECT_FALSE(FitSphereToPlanes(planes, Vector3d::Zero(), free));
  // Normals pointing inwards: the fitted radius is negative.
  std::vector<OrientedPlane> inward = SpherePlanes(Vector3d::Zero(), 1.0, 20);
  for (auto& p : inward) p.normal = -p.normal;
  EXPECT_FALSE(FitSphereToPlanes(inward, Vector3d::Zero(), free));
  EXPECT_FALSE(FitSphereToPlanes({}, Vector3d::Zero(), free));
  // The centre fixed: only the radius is fitted (the mean signed distance).
  std::optional<Sphere> s =
      FitSphereToPlanes(SpherePlanes(Vector3d::Zero(), 2.0, 10), Vector3d::Zero(), {});
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->radius, 2.0, 1e-12);
}

TEST(SqemTest, ZScoreInliers) {
  std::vector<double> v = {1, 1.1, 0.9, 1.05, 0.95, 1, 1, 10};
  std::vector<std::size_t> in = ZScoreInliers(v, 1.96);
  EXPECT_EQ(in, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
  std::vector<double> same(5, 2.0);
  EXPECT_EQ(ZScoreInliers(same, 1.96).size(), 5u);
  EXPECT_TRUE(ZScoreInliers({}, 1.96).empty());
}

}  // namespace
}  // namespace skeletonlab::algo
