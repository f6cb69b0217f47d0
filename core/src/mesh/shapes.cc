#include "skeletonlab/mesh/shapes.h"

#include <cmath>
#include <numbers>

namespace skeletonlab {
namespace {

// Two triangles for the quad a-b-c-d (in order around it).
void AddQuad(std::vector<Face>* faces, std::uint32_t a, std::uint32_t b, std::uint32_t c,
             std::uint32_t d) {
  faces->push_back({a, b, c});
  faces->push_back({a, c, d});
}

TriangleMesh Oriented(TriangleMesh mesh) {
  OrientOutward(&mesh);
  return mesh;
}

}  // namespace

TriangleMesh MakeBoxMesh(const Vec3& min, const Vec3& max) {
  SKL_CHECK((min.array() < max.array()).all());
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? max.x() : min.x(), i & 2 ? max.y() : min.y(),
                            i & 4 ? max.z() : min.z());
  AddQuad(&m.faces, 0, 2, 3, 1);  // z = min
  AddQuad(&m.faces, 4, 5, 7, 6);  // z = max
  AddQuad(&m.faces, 0, 1, 5, 4);  // y = min
  AddQuad(&m.faces, 2, 6, 7, 3);  // y = max
  AddQuad(&m.faces, 0, 4, 6, 2);  // x = min
  AddQuad(&m.faces, 1, 3, 7, 5);  // x = max
  return Oriented(std::move(m));
}

TriangleMesh MakeSphereMesh(const Vec3& center, double radius, int rings, int segments) {
  SKL_CHECK(radius > 0 && rings >= 2 && segments >= 3);
  TriangleMesh m;
  const double pi = std::numbers::pi;
  m.vertices.push_back(center + Vec3(0, 0, radius));
  for (int k = 1; k < rings; ++k) {
    double phi = pi * k / rings;
    for (int j = 0; j < segments; ++j) {
      double theta = 2 * pi * j / segments;
      m.vertices.push_back(center + radius * Vec3(std::sin(phi) * std::cos(theta),
                                                  std::sin(phi) * std::sin(theta), std::cos(phi)));
    }
  }
  m.vertices.push_back(center - Vec3(0, 0, radius));
  const std::uint32_t s = static_cast<std::uint32_t>(segments);
  auto ring = [&](int k, int j) {
    return 1 + static_cast<std::uint32_t>(k - 1) * s + (j % segments);
  };
  const std::uint32_t south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int k = 1; k + 1 < rings; ++k)
    for (int j = 0; j < segments; ++j)
      AddQuad(&m.faces, ring(k, j), ring(k + 1, j), ring(k + 1, j + 1), ring(k, j + 1));
  for (int j = 0; j < segments; ++j)
    m.faces.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  return Oriented(std::move(m));
}

TriangleMesh MakeTubeMesh(std::span<const Vec3> axis, std::span<const double> radii, int segments) {
  SKL_CHECK(axis.size() >= 2 && segments >= 3);
  SKL_CHECK(radii.size() == 1 || radii.size() == axis.size());
  const std::size_t n = axis.size();
  const double pi = std::numbers::pi;
  TriangleMesh m;
  m.vertices.reserve(n * static_cast<std::size_t>(segments) + 2);
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 tangent = (axis[std::min(i + 1, n - 1)] - axis[i == 0 ? 0 : i - 1]).normalized();
    SKL_CHECK(tangent.allFinite());
    if (i == 0) {
      Vec3 seed = std::abs(tangent.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      normal = (seed - seed.dot(tangent) * tangent).normalized();
    } else {
      normal = (normal - normal.dot(tangent) * tangent).normalized();
    }
    Vec3 binormal = tangent.cross(normal);
    double r = radii.size() == 1 ? radii[0] : radii[i];
    SKL_CHECK(r > 0);
    for (int j = 0; j < segments; ++j) {
      double theta = 2 * pi * j / segments;
      m.vertices.push_back(axis[i] + r * (std::cos(theta) * normal + std::sin(theta) * binormal));
    }
  }
  const std::uint32_t s = static_cast<std::uint32_t>(segments);
  auto at = [&](std::size_t i, int j) {
    return static_cast<std::uint32_t>(i) * s + static_cast<std::uint32_t>(j % segments);
  };
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (int j = 0; j < segments; ++j)
      AddQuad(&m.faces, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  const std::uint32_t start = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(axis[0]);
  const std::uint32_t end = start + 1;
  m.vertices.push_back(axis[n - 1]);
  for (int j = 0; j < segments; ++j) {
    m.faces.push_back({start, at(0, j + 1), at(0, j)});
    m.faces.push_back({end, at(n - 1, j), at(n - 1, j + 1)});
  }
  return Oriented(std::move(m));
}

TriangleMesh MakeTorusMesh(const Vec3& center, double major, double minor, int major_segments,
                           int minor_segments) {
  SKL_CHECK(0 < minor && minor < major && major_segments >= 3 && minor_segments >= 3);
  const double pi = std::numbers::pi;
  TriangleMesh m;
  for (int i = 0; i < major_segments; ++i) {
    double u = 2 * pi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      double v = 2 * pi * j / minor_segments;
      double w = major + minor * std::cos(v);
      m.vertices.push_back(center + Vec3(w * std::cos(u), w * std::sin(u), minor * std::sin(v)));
    }
  }
  auto at = [&](int i, int j) {
    return static_cast<std::uint32_t>((i % major_segments) * minor_segments + (j % minor_segments));
  };
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j)
      AddQuad(&m.faces, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return Oriented(std::move(m));
}

}  // namespace skeletonlab
