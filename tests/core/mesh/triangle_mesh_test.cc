#include "skeletonlab/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "skeletonlab/mesh/shapes.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

TriangleMesh Tetra(const Vec3& offset) {
  TriangleMesh m;
  m.vertices = {offset + Vec3(0, 0, 0), offset + Vec3(1, 0, 0), offset + Vec3(0, 1, 0),
                offset + Vec3(0, 0, 1)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

TriangleMesh Append(TriangleMesh a, const TriangleMesh& b) {
  std::uint32_t base = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Face f : b.faces) a.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  return a;
}

TEST(TriangleMeshTest, ValidateRefusesBadIndicesAndValues) {
  TriangleMesh m = Tetra(Vec3::Zero());
  EXPECT_OK(ValidateMesh(m));
  m.faces.push_back({0, 1, 9});
  EXPECT_EQ(ValidateMesh(m).reason(), "BAD_MESH");
  m = Tetra(Vec3::Zero());
  m.faces.push_back({0, 1, 1});
  EXPECT_EQ(ValidateMesh(m).code(), StatusCode::kInvalidArgument);
  m = Tetra(Vec3::Zero());
  m.vertices[2].y() = std::nan("");
  EXPECT_EQ(ValidateMesh(m).code(), StatusCode::kInvalidArgument);
  EXPECT_OK(ValidateMesh(TriangleMesh{}));
}

TEST(TriangleMeshTest, InfoOfClosedShapes) {
  const double pi = std::numbers::pi;
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double volume, tolerance;
  };
  std::vector<Vec3> axis = {Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 2), Vec3(0, 0, 3)};
  std::vector<double> radius = {0.5};
  std::vector<Case> cases;
  cases.push_back({"box", MakeBoxMesh(Vec3(-1, -2, -3), Vec3(1, 2, 3)), 48.0, 1e-12});
  cases.push_back({"sphere", MakeSphereMesh(Vec3(1, 2, 3), 2.0, 64, 128), 4.0 / 3 * pi * 8, 0.01});
  cases.push_back({"tube", MakeTubeMesh(axis, radius, 256), pi * 0.25 * 3, 0.001});
  cases.push_back({"torus", MakeTorusMesh(Vec3::Zero(), 3, 1, 256, 128), 2 * pi * pi * 3, 0.002});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_OK(ValidateMesh(c.mesh));
    MeshInfo info = ComputeMeshInfo(c.mesh);
    EXPECT_TRUE(info.closed);
    EXPECT_TRUE(info.manifold);
    EXPECT_TRUE(info.oriented);
    EXPECT_EQ(info.components, 1u);
    EXPECT_EQ(info.degenerate_faces, 0u);
    EXPECT_NEAR(info.volume, c.volume, c.volume * c.tolerance);  // positive: outward
  }
  MeshInfo box = ComputeMeshInfo(cases[0].mesh);
  EXPECT_EQ(box.bounds_min, Vec3(-1, -2, -3));
  EXPECT_EQ(box.bounds_max, Vec3(1, 2, 3));
  EXPECT_NEAR(box.Diagonal(), std::sqrt(4 + 16 + 36.0), 1e-12);
  // The torus has genus 1: V - E + F = 0.
  MeshInfo torus = ComputeMeshInfo(cases[3].mesh);
  EXPECT_EQ(static_cast<long>(torus.vertices) - static_cast<long>(torus.faces * 3 / 2) +
                static_cast<long>(torus.faces),
            0);
}

TEST(TriangleMeshTest, OpenNonManifoldAndDisconnected) {
  TriangleMesh open = Tetra(Vec3::Zero());
  open.faces.pop_back();
  MeshInfo info = ComputeMeshInfo(open);
  EXPECT_FALSE(info.closed);
  EXPECT_TRUE(info.manifold);
  EXPECT_EQ(info.boundary_edges, 3u);

  // Two tetrahedra sharing one vertex: every edge has two faces, but the
  // shared vertex has two fans.
  TriangleMesh pinched = Tetra(Vec3::Zero());
  pinched.vertices.insert(pinched.vertices.end(), {Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)});
  const std::uint32_t b[4] = {0, 4, 5, 6};
  for (Face f : Tetra(Vec3::Zero()).faces) pinched.faces.push_back({b[f[0]], b[f[1]], b[f[2]]});
  ASSERT_OK(ValidateMesh(pinched));
  info = ComputeMeshInfo(pinched);
  EXPECT_TRUE(info.closed);
  EXPECT_FALSE(info.manifold);
  EXPECT_EQ(info.non_manifold_vertices, 1u);
  EXPECT_EQ(info.non_manifold_edges, 0u);

  TriangleMesh two = Append(Tetra(Vec3::Zero()), Tetra(Vec3(5, 0, 0)));
  two.vertices.push_back(Vec3(9, 9, 9));  // unreferenced
  info = ComputeMeshInfo(two);
  EXPECT_EQ(info.components, 2u);
  EXPECT_EQ(info.unreferenced_vertices, 1u);
  EXPECT_EQ(info.bounds_max, Vec3(6, 1, 1));
  std::vector<TriangleMesh> parts = SplitComponents(two);
  ASSERT_EQ(parts.size(), 2u);
  for (const TriangleMesh& p : parts) {
    EXPECT_EQ(p.VertexCount(), 4u);
    EXPECT_EQ(p.FaceCount(), 4u);
    EXPECT_TRUE(ComputeMeshInfo(p).closed);
  }
  EXPECT_EQ(parts[1].vertices[0], Vec3(5, 0, 0));
}

TEST(TriangleMeshTest, OrientOutwardRepairsFlippedFaces) {
  TriangleMesh m = MakeSphereMesh(Vec3::Zero(), 1.0, 8, 12);
  double volume = ComputeMeshInfo(m).volume;
  // Flip every face (inside out), then a few faces back (inconsistent).
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  for (std::size_t i = 0; i < m.faces.size(); i += 7) std::swap(m.faces[i][1], m.faces[i][2]);
  EXPECT_FALSE(ComputeMeshInfo(m).oriented);
  OrientResult r = OrientOutward(&m);
  EXPECT_TRUE(r.orientable);
  EXPECT_GT(r.flipped_faces, 0u);
  MeshInfo info = ComputeMeshInfo(m);
  EXPECT_TRUE(info.oriented);
  EXPECT_NEAR(info.volume, volume, 1e-12);
  EXPECT_EQ(OrientOutward(&m).flipped_faces, 0u);
}

TEST(TriangleMeshTest, MoebiusStripIsNotOrientable) {
  TriangleMesh m;
  const int n = 12;
  const double pi = std::numbers::pi;
  for (int i = 0; i < n; ++i) {
    double u = 2 * pi * i / n;
    for (double s : {-0.3, 0.3}) {
      double w = 1 + s * std::cos(u / 2);
      m.vertices.push_back(Vec3(w * std::cos(u), w * std::sin(u), s * std::sin(u / 2)));
    }
  }
  for (int i = 0; i < n; ++i) {
    std::uint32_t a = 2 * i, b = 2 * i + 1;
    std::uint32_t c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    m.faces.push_back({a, c, b});
    m.faces.push_back({b, c, d});
  }
  ASSERT_OK(ValidateMesh(m));
  EXPECT_FALSE(OrientOutward(&m).orientable);
  EXPECT_OK(ValidateMesh(m));
}

TEST(TriangleMeshTest, TriangulatePolygonCases) {
  std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  std::vector<Face> out;
  std::vector<std::uint32_t> quad = {0, 1, 2, 3};
  EXPECT_EQ(TriangulatePolygon(v, quad, &out), 2u);
  std::vector<std::uint32_t> repeated = {0, 1, 1, 2, 0};  // consecutive repeats dropped
  out.clear();
  EXPECT_EQ(TriangulatePolygon(v, repeated, &out), 1u);
  EXPECT_EQ(out[0], (Face{0, 1, 2}));
  std::vector<std::uint32_t> two = {0, 1, 0};
  out.clear();
  EXPECT_EQ(TriangulatePolygon(v, two, &out), 0u);
  // Collinear corners: still n - 2 triangles, no crash.
  std::vector<Vec3> line = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  out.clear();
  EXPECT_EQ(TriangulatePolygon(line, quad, &out), 2u);
}

}  // namespace
}  // namespace skeletonlab
