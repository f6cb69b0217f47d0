#include "skeletonlab/mesh/mesh_io.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>

#include "testing/test_util.h"

namespace skeletonlab {
namespace {

const std::string kMeshDir = std::string(SKELETONLAB_TEST_DATA_DIR) + "/meshes/";

// A unit cube as OFF text: 8 vertices, 12 triangles, closed.
const char* kCubeOff = R"(OFF
# unit cube
8 12 0
0 0 0
1 0 0
0 1 0
1 1 0
0 0 1
1 0 1
0 1 1
1 1 1
3 0 2 3
3 0 3 1
3 4 5 7
3 4 7 6
3 0 1 5
3 0 5 4
3 2 6 7
3 2 7 3
3 0 4 6
3 0 6 2
3 1 3 7
3 1 7 5
)";

void ExpectClosedCube(const MeshImport& m) {
  EXPECT_EQ(m.mesh.VertexCount(), 8u);
  EXPECT_EQ(m.mesh.FaceCount(), 12u);
  MeshInfo info = ComputeMeshInfo(m.mesh);
  EXPECT_TRUE(info.closed);
  EXPECT_TRUE(info.manifold);
  EXPECT_TRUE(info.oriented);
  EXPECT_EQ(info.components, 1u);
  EXPECT_NEAR(info.area, 6.0, 1e-12);
  EXPECT_NEAR(std::abs(info.volume), 1.0, 1e-12);
}

TEST(MeshIoTest, ReadsOff) {
  StatusOr<MeshImport> m = ParseMesh(kCubeOff, MeshFormat::kOff);
  ASSERT_OK(m);
  ExpectClosedCube(*m);
  EXPECT_EQ(m->report.format, MeshFormat::kOff);
  EXPECT_TRUE(m->report.notes.empty());
  EXPECT_EQ(m->mesh.vertices[7], Vec3(1, 1, 1));
}

TEST(MeshIoTest, OffVariants) {
  // Counts on the header line, colours after vertices and faces, CRLF lines.
  std::string off =
      "COFF 4 4 0\r\n0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n0 1 0 1 2 3 4\r\n0 0 1 1 1 1 "
      "1\r\n3 0 2 1 10 20 30\r\n3 0 1 3\r\n3 1 2 3\r\n3 0 3 2\r\n";
  StatusOr<MeshImport> m = ParseMesh(off);
  ASSERT_OK(m);
  EXPECT_EQ(m->mesh.FaceCount(), 4u);
  EXPECT_TRUE(ComputeMeshInfo(m->mesh).closed);
  // No header keyword: the counts come first.
  ASSERT_OK(ParseMesh("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::kOff));
}

TEST(MeshIoTest, OffRefusals) {
  auto code = [](std::string_view text) { return ParseMesh(text, MeshFormat::kOff).status(); };
  Status s = code("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.reason(), "BAD_INDEX");
  EXPECT_EQ(s.line(), 6);
  s = code("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(s.reason(), "NON_FINITE");
  EXPECT_EQ(s.line(), 4);
  s = code("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(s.reason(), "MALFORMED");
  EXPECT_EQ(s.line(), 4);
  s = code("OFF\n8 12 0\n0 0 0\n1 0 0\n");
  EXPECT_EQ(s.reason(), "TRUNCATED");
  s = code("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
  EXPECT_EQ(s.reason(), "MALFORMED");  // announces 4 corners, lists 3
  s = code("OFF\n100000000000 1 0\n0 0 0\n");
  EXPECT_EQ(s.reason(), "TRUNCATED");  // absurd counts are refused before allocating
  s = code("OFF BINARY\n");
  EXPECT_EQ(s.reason(), "UNSUPPORTED");
  s = code("4OFF\n1 0 0\n0 0 0 0\n");
  EXPECT_EQ(s.reason(), "UNSUPPORTED");
  s = code("");
  EXPECT_EQ(s.reason(), "EMPTY");
  s = code("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_EQ(s.reason(), "EMPTY");  // a point cloud is not a mesh
}

TEST(MeshIoTest, DropsDegenerateFacesAndReportsThem) {
  StatusOr<MeshImport> m =
      ParseMesh("OFF\n3 3 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 0 1\n2 0 1\n", MeshFormat::kOff);
  ASSERT_OK(m);
  EXPECT_EQ(m->mesh.FaceCount(), 1u);
  EXPECT_EQ(m->report.faces_dropped, 2u);
  EXPECT_FALSE(m->report.notes.empty());
}

TEST(MeshIoTest, TriangulatesPolygons) {
  // A cube of quads (OBJ) and a planar concave L-shaped hexagon (OFF).
  StatusOr<MeshImport> cube = ReadMeshFile(kMeshDir + "quad_cube.obj");
  ASSERT_OK(cube);
  ExpectClosedCube(*cube);
  EXPECT_EQ(cube->report.polygons_triangulated, 6u);

  StatusOr<MeshImport> l = ParseMesh(
      "OFF\n6 1 0\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n6 0 1 2 3 4 5\n", MeshFormat::kOff);
  ASSERT_OK(l);
  ASSERT_EQ(l->mesh.FaceCount(), 4u);
  MeshInfo info = ComputeMeshInfo(l->mesh);
  EXPECT_NEAR(info.area, 3.0, 1e-12);  // ear clipping never covers the notch
  EXPECT_TRUE(info.oriented);
  EXPECT_EQ(info.boundary_edges, 6u);
  for (const Face& f : l->mesh.faces) {
    const Vec3& a = l->mesh.vertices[f[0]];
    const Vec3& b = l->mesh.vertices[f[1]];
    const Vec3& c = l->mesh.vertices[f[2]];
    EXPECT_GT((b - a).cross(c - a).z(), 0);  // the polygon's orientation is kept
  }
}

TEST(MeshIoTest, ReadsObj) {
  std::string obj =
      "# comment\nmtllib x.mtl\no cube\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1 1.0\nvt 0 0\nvn 0 0 1\n"
      "g faces\nusemtl m\ns 1\nf 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf -3 -2 -1\nf 1 4 3\nl 1 2\n";
  StatusOr<MeshImport> m = ParseMesh(obj);
  ASSERT_OK(m);
  EXPECT_EQ(m->report.format, MeshFormat::kObj);
  EXPECT_EQ(m->mesh.FaceCount(), 4u);
  EXPECT_EQ(m->mesh.faces[2], (Face{1, 2, 3}));  // negative indices are relative
  EXPECT_TRUE(ComputeMeshInfo(m->mesh).closed);
  EXPECT_FALSE(m->report.notes.empty());  // the skipped polyline

  Status s = ParseMesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", MeshFormat::kObj).status();
  EXPECT_EQ(s.reason(), "BAD_INDEX");
  EXPECT_EQ(s.line(), 4);
  s = ParseMesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", MeshFormat::kObj).status();
  EXPECT_EQ(s.reason(), "BAD_INDEX");
  s = ParseMesh("v 0 0 0\nv 1 inf 0\n", MeshFormat::kObj).status();
  EXPECT_EQ(s.reason(), "NON_FINITE");
  EXPECT_EQ(s.line(), 2);
  s = ParseMesh("v 0 0\n", MeshFormat::kObj).status();
  EXPECT_EQ(s.reason(), "MALFORMED");
  s = ParseMesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf a b c\n", MeshFormat::kObj).status();
  EXPECT_EQ(s.reason(), "MALFORMED");
}

// Binary builders for PLY and STL tests.
template <typename T>
void Put(std::string* out, T value, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big))
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  out->append(bytes, sizeof(T));
}

// A tetrahedron as binary PLY with an extra vertex property, a per-face
// property after the list, and an extra "edge" element.
std::string TetraPly(bool big_endian) {
  std::string s = std::string("ply\nformat ") +
                  (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\nproperty float "
                  "y\nproperty double z\nproperty uchar red\nelement face 4\nproperty list uchar "
                  "int vertex_indices\nproperty short flags\nelement edge 1\nproperty int "
                  "vertex1\nproperty int vertex2\nend_header\n";
  const float xy[4][2] = {{0, 0}, {1, 0}, {0, 1}, {0, 0}};
  const double z[4] = {0, 0, 0, 1};
  for (int i = 0; i < 4; ++i) {
    Put<float>(&s, xy[i][0], big_endian);
    Put<float>(&s, xy[i][1], big_endian);
    Put<double>(&s, z[i], big_endian);
    Put<std::uint8_t>(&s, 200, big_endian);
  }
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& f : faces) {
    Put<std::uint8_t>(&s, 3, big_endian);
    for (int v : f) Put<std::int32_t>(&s, v, big_endian);
    Put<std::int16_t>(&s, -1, big_endian);
  }
  Put<std::int32_t>(&s, 0, big_endian);
  Put<std::int32_t>(&s, 1, big_endian);
  return s;
}

TEST(MeshIoTest, ReadsBinaryPlyBothEndians) {
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    StatusOr<MeshImport> m = ParseMesh(TetraPly(big));
    ASSERT_OK(m);
    EXPECT_EQ(m->report.format, MeshFormat::kPly);
    EXPECT_EQ(m->mesh.VertexCount(), 4u);
    EXPECT_EQ(m->mesh.FaceCount(), 4u);
    EXPECT_EQ(m->mesh.vertices[3], Vec3(0, 0, 1));
    EXPECT_EQ(m->mesh.faces[1], (Face{0, 1, 3}));
    MeshInfo info = ComputeMeshInfo(m->mesh);
    EXPECT_TRUE(info.closed);
    EXPECT_NEAR(info.volume, 1.0 / 6.0, 1e-12);
    // Cut anywhere inside the data: refused, never a crash.
    std::string whole = TetraPly(big);
    std::size_t body = whole.find("end_header\n") + 11;
    for (std::size_t cut = body; cut < whole.size(); cut += 7) {
      Status s = ParseMesh(whole.substr(0, cut), MeshFormat::kPly).status();
      EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << cut;
    }
  }
}

TEST(MeshIoTest, ReadsAsciiPly) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
      "float z\nelement face 2\nproperty list uchar uint vertex_index\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 3\n";
  StatusOr<MeshImport> m = ParseMesh(ply);
  ASSERT_OK(m);
  EXPECT_EQ(m->mesh.FaceCount(), 3u);  // the quad became two triangles
  EXPECT_EQ(m->report.polygons_triangulated, 1u);

  std::string bad = ply;
  bad.replace(bad.find("3 0 2 3"), 7, "3 0 2 9");
  Status s = ParseMesh(bad).status();
  EXPECT_EQ(s.reason(), "BAD_INDEX");
  EXPECT_EQ(s.line(), 15);
  // Found by fuzzing: an index beyond any integer was converted unchecked.
  bad = ply;
  bad.replace(bad.find("3 0 2 3"), 7, "3 0 2 1e300");
  EXPECT_EQ(ParseMesh(bad).status().reason(), "BAD_INDEX");
  s = ParseMesh(ply.substr(0, ply.size() - 8)).status();
  EXPECT_EQ(s.reason(), "TRUNCATED");
  s = ParseMesh("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n")
          .status();
  EXPECT_EQ(s.reason(), "MALFORMED");  // no y, z
  s = ParseMesh("ply\nformat ascii 1.0\nelement vertex 1\n").status();
  EXPECT_EQ(s.reason(), "TRUNCATED");  // no end_header
  s = ParseMesh(
          "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty "
          "float y\nproperty float z\nend_header\n0 0 0\n")
          .status();
  EXPECT_EQ(s.reason(), "TRUNCATED");
}

std::string TetraStlBinary(bool header_says_solid) {
  std::string s(80, ' ');
  if (header_says_solid) s.replace(0, 5, "solid");
  Put<std::uint32_t>(&s, 4, false);
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (const auto& f : faces) {
    for (int k = 0; k < 3; ++k) Put<float>(&s, 0.f, false);  // normal, ignored
    for (int c : f)
      for (int k = 0; k < 3; ++k) Put<float>(&s, v[c][k], false);
    Put<std::uint16_t>(&s, 0, false);
  }
  return s;
}

TEST(MeshIoTest, ReadsStlAndWeldsCorners) {
  for (bool solid : {false, true}) {
    StatusOr<MeshImport> m = ParseMesh(TetraStlBinary(solid));
    ASSERT_OK(m);
    EXPECT_EQ(m->report.format, MeshFormat::kStl);
    EXPECT_EQ(m->mesh.VertexCount(), 4u);
    EXPECT_EQ(m->report.vertices_welded, 8u);
    EXPECT_TRUE(ComputeMeshInfo(m->mesh).closed);
  }
  std::string bin = TetraStlBinary(false);
  EXPECT_EQ(ParseMesh(bin.substr(0, 120), MeshFormat::kStl).status().reason(), "TRUNCATED");
  EXPECT_EQ(ParseMesh(bin.substr(0, 50), MeshFormat::kStl).status().reason(), "TRUNCATED");

  std::string ascii =
      "solid t\n"
      " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n"
      "  endloop\n endfacet\n"
      " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 0 1\n"
      "  endloop\n endfacet\n"
      " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n   vertex 0 0 1\n"
      "  endloop\n endfacet\n"
      " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n   vertex 0 1 0\n"
      "  endloop\n endfacet\n"
      "endsolid t\n";
  StatusOr<MeshImport> m = ParseMesh(ascii);
  ASSERT_OK(m);
  EXPECT_EQ(m->mesh.VertexCount(), 4u);
  EXPECT_TRUE(ComputeMeshInfo(m->mesh).closed);
  EXPECT_TRUE(ComputeMeshInfo(m->mesh).oriented);

  Status s = ParseMesh(ascii.substr(0, ascii.size() - 12), MeshFormat::kStl).status();
  EXPECT_EQ(s.reason(), "TRUNCATED");
  std::string broken = ascii;
  broken.replace(broken.find("vertex 0 1 0"), 12, "vertex 0 q 0");
  s = ParseMesh(broken, MeshFormat::kStl).status();
  EXPECT_EQ(s.reason(), "MALFORMED");
  EXPECT_EQ(s.line(), 5);
}

TEST(MeshIoTest, RealFilesAndFormatDetection) {
  StatusOr<MeshImport> elephant = ReadMeshFile(kMeshDir + "elephant.off");
  ASSERT_OK(elephant);
  EXPECT_EQ(elephant->mesh.VertexCount(), 2775u);
  EXPECT_EQ(elephant->mesh.FaceCount(), 5558u);
  MeshInfo info = ComputeMeshInfo(elephant->mesh);
  EXPECT_TRUE(info.closed);
  EXPECT_TRUE(info.manifold);
  EXPECT_EQ(info.components, 1u);
  // Euler characteristic 2 - 2 genus: genus 3.
  std::size_t edges = elephant->mesh.FaceCount() * 3 / 2;
  EXPECT_EQ(
      static_cast<long>(info.vertices) - static_cast<long>(edges) + static_cast<long>(info.faces),
      -4);

  EXPECT_EQ(MeshFormatFromPath("a/b/Model.PLY"), MeshFormat::kPly);
  EXPECT_EQ(MeshFormatFromPath("a.b/model"), MeshFormat::kAuto);
  EXPECT_EQ(SniffMeshFormat(kCubeOff), MeshFormat::kOff);
  EXPECT_EQ(SniffMeshFormat("v 0 0 0\n"), MeshFormat::kObj);
}

TEST(MeshIoTest, BrokenFilesAreRefused) {
  EXPECT_EQ(ReadMeshFile(kMeshDir + "empty.off").status().reason(), "EMPTY");
  EXPECT_EQ(ReadMeshFile(kMeshDir + "garbage.off").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadMeshFile(kMeshDir + "truncated.off").status().reason(), "TRUNCATED");
  EXPECT_EQ(ReadMeshFile(kMeshDir + "no_such_file.off").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ParseMesh("\x01\x02 nothing").status().reason(), "UNKNOWN_FORMAT");
  // Open and non-manifold meshes are read (for display); their facts say so.
  StatusOr<MeshImport> open = ReadMeshFile(kMeshDir + "open_cube.off");
  ASSERT_OK(open);
  EXPECT_FALSE(ComputeMeshInfo(open->mesh).closed);
  EXPECT_EQ(ComputeMeshInfo(open->mesh).boundary_edges, 4u);
  StatusOr<MeshImport> nm = ReadMeshFile(kMeshDir + "non_manifold.off");
  ASSERT_OK(nm);
  EXPECT_FALSE(ComputeMeshInfo(nm->mesh).manifold);
  EXPECT_EQ(ComputeMeshInfo(nm->mesh).non_manifold_edges, 1u);
}

TEST(MeshIoTest, RandomBytesNeverCrash) {
  // Mutations of valid files of every format: any outcome but a crash.
  std::vector<std::string> seeds = {kCubeOff, TetraPly(false), TetraStlBinary(true),
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"};
  unsigned state = 12345;
  auto next = [&]() {
    state = state * 1103515245u + 12345u;
    return state >> 8;
  };
  for (const std::string& seed : seeds) {
    for (int trial = 0; trial < 300; ++trial) {
      std::string s = seed;
      int edits = 1 + static_cast<int>(next() % 4);
      for (int e = 0; e < edits && !s.empty(); ++e)
        s[next() % s.size()] = static_cast<char>(next());
      StatusOr<MeshImport> m = ParseMesh(s);
      if (m.ok()) EXPECT_OK(ValidateMesh(m->mesh));
    }
  }
}

}  // namespace
}  // namespace skeletonlab
