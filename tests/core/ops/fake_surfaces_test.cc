// The analytic surfaces of testing/fake_surfaces.h, checked against closed-form
// answers, since operation tests rely on them being exact.
#include "testing/fake_surfaces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace skeletonlab {
namespace {

using testing::CylinderSurface;
using testing::SphereSurface;

void ExpectNear(const Vec3& got, const Vec3& want, double tol = 1e-12) {
  EXPECT_LE((got - want).norm(), tol) << got.transpose() << " vs " << want.transpose();
}

TEST(FakeSphereTest, ClosestPointInsideTestAndBounds) {
  SphereSurface s(Vec3(1, 2, 3), 2);
  SurfacePoint out = s.Closest(Vec3(1, 2, 8));
  ExpectNear(out.point, Vec3(1, 2, 5));
  ExpectNear(out.normal, Vec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(out.distance, 3);
  SurfacePoint in = s.Closest(Vec3(1, 2, 3.5));
  ExpectNear(in.point, Vec3(1, 2, 5));
  EXPECT_DOUBLE_EQ(in.distance, 1.5);
  EXPECT_DOUBLE_EQ(s.Closest(Vec3(1, 2, 3)).distance, 2);
  EXPECT_TRUE(s.IsClosed());
  EXPECT_TRUE(s.IsInside(Vec3(1, 2, 3)));
  EXPECT_TRUE(s.IsInside(Vec3(2.9, 2, 3)));
  EXPECT_FALSE(s.IsInside(Vec3(3, 2, 3)));  // on the surface: not strictly inside
  EXPECT_FALSE(s.IsInside(Vec3(3, 4, 3)));
  ExpectNear(s.BoundsMin(), Vec3(-1, 0, 1));
  ExpectNear(s.BoundsMax(), Vec3(3, 4, 5));
}

TEST(FakeSphereTest, RayHits) {
  SphereSurface s(Vec3(1, 2, 3), 2);
  std::vector<RayHit> through = s.CastRay(Vec3(-5, 2, 3), Vec3(1, 0, 0));
  ASSERT_EQ(through.size(), 2u);
  EXPECT_DOUBLE_EQ(through[0].t, 4);
  EXPECT_DOUBLE_EQ(through[1].t, 8);
  ExpectNear(through[0].normal, Vec3(-1, 0, 0));
  ExpectNear(through[1].point, Vec3(3, 2, 3));
  std::vector<RayHit> from_inside = s.CastRay(Vec3(1, 2, 3), Vec3(0, -1, 0));
  ASSERT_EQ(from_inside.size(), 1u);
  ExpectNear(from_inside[0].point, Vec3(1, 0, 3));
  EXPECT_EQ(s.CastRay(Vec3(-5, 4, 3), Vec3(1, 0, 0)).size(), 1u);  // tangent
  EXPECT_TRUE(s.CastRay(Vec3(-5, 4.5, 3), Vec3(1, 0, 0)).empty());
  EXPECT_TRUE(s.CastRay(Vec3(-5, 2, 3), Vec3(-1, 0, 0)).empty());  // behind the origin
}

TEST(FakeSphereTest, PlaneSectionIsACircle) {
  SphereSurface s(Vec3(1, 2, 3), 2);
  std::vector<SectionCurve> c = s.Section(Vec3(0, 0, 4), Vec3(0, 0, 3));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].closed);
  EXPECT_EQ(c[0].points.size(), 64u);
  for (const Vec3& p : c[0].points) {
    EXPECT_NEAR(p.z(), 4, 1e-12);
    EXPECT_NEAR((p - Vec3(1, 2, 4)).norm(), std::sqrt(3.0), 1e-12);
  }
  EXPECT_TRUE(s.Section(Vec3(0, 0, 5.5), Vec3(0, 0, 1)).empty());
}

TEST(FakeCylinderTest, ClosestPointOnTubeCapsAndRims) {
  CylinderSurface c(Vec3(0, 0, 0), Vec3(0, 0, 4), 1);
  SurfacePoint side = c.Closest(Vec3(3, 0, 2));
  ExpectNear(side.point, Vec3(1, 0, 2));
  ExpectNear(side.normal, Vec3(1, 0, 0));
  EXPECT_DOUBLE_EQ(side.distance, 2);
  SurfacePoint bottom = c.Closest(Vec3(0.5, 0, 0.2));  // inside, nearest the bottom cap
  ExpectNear(bottom.point, Vec3(0.5, 0, 0));
  ExpectNear(bottom.normal, Vec3(0, 0, -1));
  EXPECT_DOUBLE_EQ(bottom.distance, 0.2);
  SurfacePoint inner = c.Closest(Vec3(0, 0.2, 2));  // inside, nearest the tube
  ExpectNear(inner.point, Vec3(0, 1, 2));
  EXPECT_DOUBLE_EQ(inner.distance, 0.8);
  SurfacePoint top = c.Closest(Vec3(0.5, 0, 5));
  ExpectNear(top.point, Vec3(0.5, 0, 4));
  ExpectNear(top.normal, Vec3(0, 0, 1));
  SurfacePoint rim = c.Closest(Vec3(2, 0, 5));
  ExpectNear(rim.point, Vec3(1, 0, 4));
  ExpectNear(rim.normal, Vec3(1, 0, 1).normalized());
  EXPECT_DOUBLE_EQ(rim.distance, std::sqrt(2.0));
  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 4), 1, false);
  EXPECT_FALSE(open.IsClosed());
  SurfacePoint beyond = open.Closest(Vec3(0, 0, 5));  // no cap: the rim circle
  EXPECT_DOUBLE_EQ(beyond.distance, std::sqrt(2.0));
}

TEST(FakeCylinderTest, ClosestIsNeverFartherThanAnySurfaceSample) {
  CylinderSurface c(Vec3(1, -1, 0), Vec3(3, 2, 1), 0.75);
  Vec3 u = Vec3(2, 3, 1).normalized(), e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  double len = Vec3(2, 3, 1).norm();
  std::vector<Vec3> samples;
  for (int i = 0; i <= 40; ++i)
    for (int k = 0; k < 48; ++k) {
      double phi = 2 * M_PI * k / 48;
      Vec3 radial = std::cos(phi) * e1 + std::sin(phi) * e2;
      samples.push_back(Vec3(1, -1, 0) + len * i / 40 * u + 0.75 * radial);
      for (double cap : {0.0, len})
        samples.push_back(Vec3(1, -1, 0) + cap * u + 0.75 * (i / 40.0) * radial);
    }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-2, 5);
  for (int n = 0; n < 200; ++n) {
    Vec3 p(coord(rng), coord(rng), coord(rng));
    SurfacePoint out = c.Closest(p);
    EXPECT_NEAR((p - out.point).norm(), out.distance, 1e-12);
    EXPECT_NEAR(c.Closest(out.point).distance, 0, 1e-12);  // the point is on the surface
    double best = 1e300;
    for (const Vec3& q : samples) best = std::min(best, (p - q).norm());
    EXPECT_LE(out.distance, best + 1e-12) << p.transpose();
  }
}

TEST(FakeCylinderTest, InsideTestAndBounds) {
  CylinderSurface c(Vec3(0, 0, 0), Vec3(0, 0, 4), 1);
  EXPECT_TRUE(c.IsInside(Vec3(0.5, 0, 2)));
  EXPECT_FALSE(c.IsInside(Vec3(0, 0, 4)));
  EXPECT_FALSE(c.IsInside(Vec3(1, 0, 2)));
  EXPECT_FALSE(c.IsInside(Vec3(0, 0, -0.1)));
  ExpectNear(c.BoundsMin(), Vec3(-1, -1, 0));
  ExpectNear(c.BoundsMax(), Vec3(1, 1, 4));
  CylinderSurface tilted(Vec3(0, 0, 0), Vec3(1, 1, 0), 1);
  ExpectNear(tilted.BoundsMin(), Vec3(-std::sqrt(0.5), -std::sqrt(0.5), -1));
  ExpectNear(tilted.BoundsMax(), Vec3(1 + std::sqrt(0.5), 1 + std::sqrt(0.5), 1));
}

TEST(FakeCylinderTest, RayHitsTubeAndCapsOnce) {
  CylinderSurface c(Vec3(0, 0, 0), Vec3(0, 0, 4), 1);
  std::vector<RayHit> across = c.CastRay(Vec3(-3, 0, 2), Vec3(1, 0, 0));
  ASSERT_EQ(across.size(), 2u);
  EXPECT_DOUBLE_EQ(across[0].t, 2);
  ExpectNear(across[0].normal, Vec3(-1, 0, 0));
  EXPECT_DOUBLE_EQ(across[1].t, 4);
  std::vector<RayHit> along = c.CastRay(Vec3(0, 0, -2), Vec3(0, 0, 1));
  ASSERT_EQ(along.size(), 2u);
  EXPECT_DOUBLE_EQ(along[0].t, 2);
  ExpectNear(along[0].normal, Vec3(0, 0, -1));
  EXPECT_DOUBLE_EQ(along[1].t, 6);
  ExpectNear(along[1].normal, Vec3(0, 0, 1));
  EXPECT_EQ(c.CastRay(Vec3(0, 0, 2), Vec3(0, 0, 1)).size(), 1u);
  // Entering exactly through the bottom rim: one hit there, one leaving the tube.
  std::vector<RayHit> rim = c.CastRay(Vec3(-2, 0, -1), Vec3(1, 0, 1).normalized());
  ASSERT_EQ(rim.size(), 2u);
  ExpectNear(rim[0].point, Vec3(-1, 0, 0), 1e-12);
  ExpectNear(rim[1].point, Vec3(1, 0, 2), 1e-12);
  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 4), 1, false);
  EXPECT_TRUE(open.CastRay(Vec3(0, 0, -2), Vec3(0, 0, 1)).empty());
}

// Every section point is on the plane and on the surface.
void ExpectOnPlaneAndSurface(const SurfaceQuery& s, const std::vector<SectionCurve>& curves,
                             const Vec3& point, const Vec3& normal) {
  for (const SectionCurve& c : curves)
    for (const Vec3& p : c.points) {
      EXPECT_NEAR((p - point).dot(normal.normalized()), 0, 1e-12);
      EXPECT_NEAR(s.Closest(p).distance, 0, 1e-12) << p.transpose();
    }
}

TEST(FakeCylinderTest, SectionsAcrossAlongAndSlanted) {
  CylinderSurface c(Vec3(0, 0, 0), Vec3(0, 0, 4), 1);
  std::vector<SectionCurve> across = c.Section(Vec3(5, 5, 2), Vec3(0, 0, 1));
  ASSERT_EQ(across.size(), 1u);
  EXPECT_TRUE(across[0].closed);
  for (const Vec3& p : across[0].points) EXPECT_NEAR(Vec3(p.x(), p.y(), 0).norm(), 1, 1e-12);
  EXPECT_TRUE(c.Section(Vec3(0, 0, 5), Vec3(0, 0, 1)).empty());

  std::vector<SectionCurve> along = c.Section(Vec3(0.5, 0, 0), Vec3(1, 0, 0));
  ASSERT_EQ(along.size(), 1u);
  EXPECT_TRUE(along[0].closed);
  EXPECT_EQ(along[0].points.size(), 4u);  // a rectangle
  ExpectOnPlaneAndSurface(c, along, Vec3(0.5, 0, 0), Vec3(1, 0, 0));
  EXPECT_TRUE(c.Section(Vec3(1.5, 0, 0), Vec3(1, 0, 0)).empty());

  // 45 degrees through the middle: a whole ellipse, semi-axes sqrt(2) and 1.
  std::vector<SectionCurve> ellipse = c.Section(Vec3(0, 0, 2), Vec3(1, 0, 1));
  ASSERT_EQ(ellipse.size(), 1u);
  EXPECT_TRUE(ellipse[0].closed);
  ExpectOnPlaneAndSurface(c, ellipse, Vec3(0, 0, 2), Vec3(1, 0, 1));
  double longest = 0;
  for (const Vec3& p : ellipse[0].points) longest = std::max(longest, (p - Vec3(0, 0, 2)).norm());
  EXPECT_NEAR(longest, std::sqrt(2.0), 1e-12);

  // Steep: the ellipse is cut by both caps; the chords close the curve.
  Vec3 steep(1, 0, 0.2);
  std::vector<SectionCurve> cut = c.Section(Vec3(0, 0, 2), steep);
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_TRUE(cut[0].closed);
  ExpectOnPlaneAndSurface(c, cut, Vec3(0, 0, 2), steep);
  int on_bottom = 0, on_top = 0;
  for (const Vec3& p : cut[0].points) {
    on_bottom += std::abs(p.z()) < 1e-12;
    on_top += std::abs(p.z() - 4) < 1e-12;
  }
  EXPECT_EQ(on_bottom, 2);
  EXPECT_EQ(on_top, 2);
  CylinderSurface open(Vec3(0, 0, 0), Vec3(0, 0, 4), 1, false);
  std::vector<SectionCurve> arcs = open.Section(Vec3(0, 0, 2), steep);
  ASSERT_EQ(arcs.size(), 2u);
  EXPECT_FALSE(arcs[0].closed);
  EXPECT_FALSE(arcs[1].closed);
  ExpectOnPlaneAndSurface(open, arcs, Vec3(0, 0, 2), steep);
  // Cut by one cap only: one open arc on the open tube.
  std::vector<SectionCurve> one = open.Section(Vec3(0, 0, 0.5), Vec3(1, 0, 1));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_FALSE(one[0].closed);
  ExpectOnPlaneAndSurface(open, one, Vec3(0, 0, 0.5), Vec3(1, 0, 1));
}

}  // namespace
}  // namespace skeletonlab
