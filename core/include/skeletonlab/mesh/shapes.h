// Closed triangle meshes of simple shapes, for tests, benchmarks and demos
// (a generated tube has a known axis and radius, so centeredness can be
// measured exactly). Every result is closed, manifold and oriented outward.
#pragma once

#include <span>

#include "skeletonlab/mesh/triangle_mesh.h"

namespace skeletonlab {

// An axis-aligned box. REQUIRES: min < max componentwise.
TriangleMesh MakeBoxMesh(const Vec3& min, const Vec3& max);

// A latitude-longitude sphere: 2 poles and (rings - 1) x segments vertices,
// 2 x segments x (rings - 1) faces. REQUIRES: radius > 0, rings >= 2,
// segments >= 3.
TriangleMesh MakeSphereMesh(const Vec3& center, double radius, int rings, int segments);

// A tube around the polyline `axis` with flat end caps: one ring of `segments`
// vertices per axis point (frames by parallel transport), radius `radii[i]` at
// point i (or radii[0] everywhere when radii has one entry). Faces:
// 2 x segments x (points - 1) + 2 x segments. The caller keeps the tube free of
// self-intersection (radius below the axis's radius of curvature).
// REQUIRES: axis.size() >= 2 with distinct consecutive points, radii.size() is 1
// or axis.size(), radii > 0, segments >= 3.
TriangleMesh MakeTubeMesh(std::span<const Vec3> axis, std::span<const double> radii, int segments);

// A torus around the z axis through `center`: tube radius `minor` around the
// circle of radius `major`. REQUIRES: 0 < minor < major, segments >= 3 each.
TriangleMesh MakeTorusMesh(const Vec3& center, double major, double minor, int major_segments,
                           int minor_segments);

}  // namespace skeletonlab
