// align-to-mesh (docs/architecture.md, "Skeleton-wide"): an initial alignment
// of the whole skeleton to the document's mesh, a starting point for manual
// alignment (paper task A6): the skeleton is moved, rotated and uniformly
// scaled so that its centroid, principal axes and extent match the mesh's.
//
// The mesh's moments are those of the solid it bounds, integrated exactly
// along a grid of 64 x 64 rays across its bounding box (so any SurfaceQuery
// will do). The skeleton's are those of its links as tubes (each link weighted
// by its length times the square of its mean radius; by its length alone when
// every radius is 0; nodes alone when there are no links). Principal axes are
// matched largest to largest; of the four proper rotations that do so, the
// one putting the most nodes inside the mesh is kept (ties: the larger total
// depth inside). The scale is the ratio of the extents along the major axis:
// the mesh's surface against the skeleton's balls (nodes alone when radii are
// 0). Radii scale with it. Articulation flags and links are unchanged.
//
// Returns FAILED_PRECONDITION for an empty skeleton (EMPTY_SKELETON), a mesh
// that is not closed (MESH_NOT_CLOSED) or encloses no volume (EMPTY_MESH).
// The report gives figures "scale", "rotation_angle" (radians) and
// "translation" (the distance the centroid moved, model units).
// Cost: 4096 ray casts and O(n) inside tests, O(n + log F) per ray.
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct AlignToMeshParams {};

StatusOr<OpResult> AlignToMesh(const Skeleton& s, const AlignToMeshParams& p,
                               const SurfaceQuery& surface);

}  // namespace skeletonlab::ops
