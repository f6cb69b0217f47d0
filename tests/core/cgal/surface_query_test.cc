#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include "skeletonlab/cgal/surface_index.h"
#include "skeletonlab/mesh/mesh_io.h"
#include "skeletonlab/mesh/shapes.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

const std::string kMeshDir = std::string(SKELETONLAB_TEST_DATA_DIR) + "/meshes/";

std::shared_ptr<const SurfaceQuery> Build(const TriangleMesh& mesh) {
  StatusOr<std::shared_ptr<const SurfaceQuery>> q = BuildSurfaceQuery(mesh);
  EXPECT_OK(q);
  return q.ok() ? *q : nullptr;
}

TEST(SurfaceQueryTest, BoxClosestInsideAndRays) {
  auto q = Build(MakeBoxMesh(Vec3(0, 0, 0), Vec3(2, 4, 6)));
  ASSERT_TRUE(q);
  EXPECT_TRUE(q->IsClosed());
  EXPECT_EQ(q->BoundsMin(), Vec3(0, 0, 0));
  EXPECT_EQ(q->BoundsMax(), Vec3(2, 4, 6));

  SurfacePoint c = q->Closest(Vec3(1, 1.5, 3));  // nearest: the face x = 0 or 2 (1 away)
  EXPECT_NEAR(c.distance, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(c.normal.x()), 1.0, 1e-12);
  EXPECT_GE(c.face, 0);
  c = q->Closest(Vec3(5, 2, 3));  // outside, beyond x = 2
  EXPECT_NEAR(c.distance, 3.0, 1e-12);
  EXPECT_TRUE(c.point.isApprox(Vec3(2, 2, 3), 1e-12));
  EXPECT_TRUE(c.normal.isApprox(Vec3(1, 0, 0), 1e-12));  // outward

  EXPECT_TRUE(q->IsInside(Vec3(1, 2, 3)));
  EXPECT_TRUE(q->IsInside(Vec3(1, 2, 5.999)));
  EXPECT_FALSE(q->IsInside(Vec3(1, 2, 6.001)));
  EXPECT_FALSE(q->IsInside(Vec3(-1, 2, 3)));
  // Points whose rays along the axes would pass through edges and vertices.
  EXPECT_TRUE(q->IsInside(Vec3(1, 2, 3)));
  EXPECT_TRUE(q->IsInside(Vec3(1, 1, 1)));
  EXPECT_FALSE(q->IsInside(Vec3(2, 4, 6)));  // a corner is on the surface

  std::vector<RayHit> hits = q->CastRay(Vec3(-1, 2, 3), Vec3(1, 0, 0));
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].t, 1.0, 1e-12);
  EXPECT_NEAR(hits[1].t, 3.0, 1e-12);
  EXPECT_LT(hits[0].normal.dot(Vec3(1, 0, 0)), 0);  // entering
  EXPECT_GT(hits[1].normal.dot(Vec3(1, 0, 0)), 0);  // leaving
  // Through the diagonal edge that splits a face in two triangles: one hit.
  hits = q->CastRay(Vec3(1, 2, 3), Vec3(0, 1, 0));
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].t, 2.0, 1e-12);
  hits = q->CastRay(Vec3(1, 2, 3), Vec3(0, 2, 3).normalized());
  ASSERT_EQ(hits.size(), 1u);  // through the box's corner region edge
  EXPECT_TRUE(q->CastRay(Vec3(-1, 2, 3), Vec3(-1, 0, 0)).empty());
}

TEST(SurfaceQueryTest, BoxSectionIsOneClosedRectangle) {
  auto q = Build(MakeBoxMesh(Vec3(0, 0, 0), Vec3(2, 4, 6)));
  ASSERT_TRUE(q);
  std::vector<SectionCurve> s = q->Section(Vec3(1, 2, 2.5), Vec3(0, 0, 1));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].closed);
  double perimeter = 0;
  for (std::size_t i = 0; i < s[0].points.size(); ++i) {
    const Vec3& a = s[0].points[i];
    const Vec3& b = s[0].points[(i + 1) % s[0].points.size()];
    EXPECT_NEAR(a.z(), 2.5, 1e-12);
    perimeter += (b - a).norm();
  }
  EXPECT_NEAR(perimeter, 12.0, 1e-9);
  EXPECT_TRUE(q->Section(Vec3(0, 0, 7), Vec3(0, 0, 1)).empty());
  // A plane through vertices of the mesh (z = 0 is a face plane, x = 1 cuts
  // through edges' midpoints, z = 6 touches the top face) never crashes.
  EXPECT_LE(q->Section(Vec3(0, 0, 6), Vec3(0, 0, 1)).size(), 1u);
  s = q->Section(Vec3(1, 2, 3), Vec3(1, 1, 0).normalized());
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].closed);
}

TEST(SurfaceQueryTest, TubeSectionsAreCircles) {
  std::vector<Vec3> axis;
  for (int i = 0; i <= 20; ++i) axis.push_back(Vec3(0, 0, 0.5 * i));
  std::vector<double> radius = {1.0};
  auto q = Build(MakeTubeMesh(axis, radius, 96));
  ASSERT_TRUE(q);
  std::vector<SectionCurve> s = q->Section(Vec3(0.3, -0.2, 4.2), Vec3(0, 0, 1));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].closed);
  EXPECT_EQ(s[0].points.size(), 192u);  // each quad's side and its diagonal
  // Points on the 96-gon: between the unit circle and cos(pi/96).
  for (const Vec3& p : s[0].points) {
    double r = std::hypot(p.x(), p.y());
    EXPECT_LE(r, 1.0 + 1e-12);
    EXPECT_GE(r, std::cos(std::numbers::pi / 96) - 1e-12);
  }
  // Each segment carries its face's outward normal.
  ASSERT_EQ(s[0].normals.size(), s[0].points.size());
  for (std::size_t i = 0; i < s[0].points.size(); ++i) {
    Vec3 mid = 0.5 * (s[0].points[i] + s[0].points[(i + 1) % s[0].points.size()]);
    Vec3 radial = Vec3(mid.x(), mid.y(), 0).normalized();
    EXPECT_GT(s[0].normals[i].dot(radial), std::cos(std::numbers::pi / 48)) << i;
  }
  // A plane along the axis cuts the tube and both caps: one closed curve.
  s = q->Section(Vec3(0, 0, 5), Vec3(1, 0, 0));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].closed);
  // The closest point from the axis is on the tube, about one radius away.
  SurfacePoint c = q->Closest(Vec3(0, 0, 5));
  EXPECT_NEAR(c.distance, 1.0, 1e-3);
  EXPECT_NEAR(c.normal.z(), 0.0, 1e-12);
  EXPECT_GT(c.normal.dot(c.point - Vec3(0, 0, 5)), 0);
}

TEST(SurfaceQueryTest, TorusSectionHasTwoComponents) {
  auto q = Build(MakeTorusMesh(Vec3::Zero(), 3.0, 1.0, 128, 64));
  ASSERT_TRUE(q);
  std::vector<SectionCurve> s = q->Section(Vec3(0, 0, 0), Vec3(0, 1, 0));
  ASSERT_EQ(s.size(), 2u);
  for (const SectionCurve& c : s) EXPECT_TRUE(c.closed);
  EXPECT_FALSE(q->IsInside(Vec3(0, 0, 0)));  // the hole
  EXPECT_TRUE(q->IsInside(Vec3(3, 0, 0)));
  EXPECT_TRUE(q->IsInside(Vec3(0, -3.5, 0.3)));
  EXPECT_EQ(q->CastRay(Vec3(-5, 0, 0), Vec3(1, 0, 0)).size(), 4u);
}

TEST(SurfaceQueryTest, InvertedMeshIsOrientedOutward) {
  TriangleMesh m = MakeSphereMesh(Vec3(1, 1, 1), 2.0, 16, 32);
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  auto q = Build(m);
  ASSERT_TRUE(q);
  SurfacePoint c = q->Closest(Vec3(1, 1, 5));
  EXPECT_GT(c.normal.z(), 0.9);
  std::vector<RayHit> hits = q->CastRay(Vec3(1, 1, 1), Vec3(0, 0, 1));
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_GT(hits[0].normal.z(), 0.9);
}

TEST(SurfaceQueryTest, RealMeshes) {
  for (const char* name : {"elephant.off", "octopus.off", "cactus.off"}) {
    SCOPED_TRACE(name);
    StatusOr<MeshImport> m = ReadMeshFile(kMeshDir + name);
    ASSERT_OK(m);
    auto q = Build(m->mesh);
    ASSERT_TRUE(q);
    EXPECT_TRUE(q->IsClosed());
    // Inside tests agree with ray parity from far away along random
    // directions, and with the closest normal's side.
    Vec3 lo = q->BoundsMin(), hi = q->BoundsMax();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    int inside = 0, agree = 0, total = 400;
    for (int i = 0; i < total; ++i) {
      Vec3 p = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
      bool in = q->IsInside(p);
      inside += in;
      SurfacePoint c = q->Closest(p);
      // The closest face's normal points away from an inside point (where the
      // closest point is inside that face, not on an edge: check only those
      // clear cases).
      double side = c.normal.dot(p - c.point);
      if (std::abs(side) > 0.999 * c.distance)
        agree += (side < 0) == in;
      else
        agree += 1;
    }
    EXPECT_GT(inside, 0);
    EXPECT_EQ(agree, total);
    // Vertices pushed slightly along the (outward) closest normal are outside.
    for (std::size_t v = 0; v < m->mesh.vertices.size(); v += 97) {
      SurfacePoint c = q->Closest(m->mesh.vertices[v]);
      double eps = 1e-4 * (hi - lo).norm();
      EXPECT_FALSE(q->IsInside(c.point + eps * c.normal)) << v;
    }
  }
}

TEST(SurfaceQueryTest, ConcurrentQueriesAgree) {
  auto q = Build(MakeTorusMesh(Vec3::Zero(), 3.0, 1.0, 64, 32));
  ASSERT_TRUE(q);
  std::vector<Vec3> points;
  for (int i = 0; i < 200; ++i)
    points.push_back(Vec3(std::sin(i) * 4, std::cos(i * 1.3) * 4, std::sin(i * 0.7)));
  std::vector<double> expected;
  for (const Vec3& p : points) expected.push_back(q->Closest(p).distance);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 5; ++round)
        for (std::size_t i = 0; i < points.size(); ++i)
          if (q->Closest(points[i]).distance != expected[i]) ++mismatches[t];
    });
  for (std::thread& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(SurfaceQueryTest, OpenMeshIsNotClosed) {
  StatusOr<MeshImport> m = ReadMeshFile(kMeshDir + "open_cube.off");
  ASSERT_OK(m);
  auto q = Build(m->mesh);
  ASSERT_TRUE(q);
  EXPECT_FALSE(q->IsClosed());
  // The open top gives an open section curve.
  std::vector<SectionCurve> s = q->Section(Vec3(0.5, 0.5, 0.5), Vec3(1, 0, 0));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_FALSE(s[0].closed);
  EXPECT_EQ(s[0].normals.size(), s[0].points.size() - 1);
  EXPECT_NEAR(q->Closest(Vec3(0.5, 0.5, 0.5)).distance, 0.5, 1e-12);
}

TEST(SurfaceQueryTest, RefusesBrokenMeshes) {
  EXPECT_EQ(BuildSurfaceQuery(TriangleMesh{}).status().reason(), "EMPTY_MESH");
  TriangleMesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.faces = {{0, 1, 2}};
  EXPECT_EQ(BuildSurfaceQuery(flat).status().reason(), "EMPTY_MESH");
  flat.faces = {{0, 1, 3}};
  EXPECT_EQ(BuildSurfaceQuery(flat).status().reason(), "BAD_MESH");
  // Non-manifold meshes are indexed (for display and distance queries).
  StatusOr<MeshImport> nm = ReadMeshFile(kMeshDir + "non_manifold.off");
  ASSERT_OK(nm);
  auto q = Build(nm->mesh);
  ASSERT_TRUE(q);
  EXPECT_FALSE(q->IsClosed());
}

}  // namespace
}  // namespace skeletonlab
