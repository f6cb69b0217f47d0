// The SurfaceQuery of a triangle mesh, on a CGAL AABB tree.
//
// Build it once per mesh and share it (it is immutable and safe to query from
// several threads); operations take it by reference and never rebuild it.
//
//   Closest   the closest point, its face and the face's outward unit normal.
//   IsInside  parity of ray crossings, voted over several rays that avoid
//             edges and vertices (robust for closed meshes); false on the
//             surface itself.
//   CastRay   every crossing of the ray, sorted; a crossing through a shared
//             edge or vertex is reported once.
//   Section   the plane's intersection as connected polylines, closed where
//             the mesh is closed, with the normal of the face each segment
//             lies in; built from exact edge crossings so that neighbouring
//             faces agree on every point.
//
// The mesh is copied and, when it is closed, its faces are oriented outward
// first (OrientOutward), so normals point out whatever the file's order.
// Zero-area faces are left out of the index (they have no normal).
#pragma once

#include <memory>

#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/mesh/triangle_mesh.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// INVALID_ARGUMENT (reason BAD_MESH) for a mesh that fails ValidateMesh, and
// (reason EMPTY_MESH) for one without a face of non-zero area. INTERNAL if
// CGAL throws. Cost O(F log F) time, O(F) memory.
StatusOr<std::shared_ptr<const SurfaceQuery>> BuildSurfaceQuery(const TriangleMesh& mesh);

}  // namespace skeletonlab
