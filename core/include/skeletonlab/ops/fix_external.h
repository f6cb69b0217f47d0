// fix-external (docs/architecture.md, "Skeleton-wide"; paper 4.4.1): moves
// every node that lies outside the document's mesh to the inside; afterwards no
// node is outside.
//
// A node N outside the mesh, whose closest face F has outward normal n_F and
// distance d, moves to N - (d + epsilon) n_F (the paper's formula). Where that
// point is not inside (the closest point is on an edge or a vertex where faces
// meet at an angle, or the shape is thinner than epsilon there), the node moves
// instead epsilon past its closest point along the direction towards it, with
// epsilon halved up to ten times, and finally to the middle of the first
// inside stretch of the ray towards its closest point. Nodes inside are left as
// they are; radii and links are unchanged.
//
// Parameters:
//   epsilon  model units, > 0; unset: 1e-3 x the diagonal of the mesh's
//            bounding box.
//
// Returns INVALID_ARGUMENT for an epsilon that is not finite and positive;
// FAILED_PRECONDITION when the mesh is not closed (MESH_NOT_CLOSED: inside
// has no meaning) or when some outside node has no inside position by any of
// the moves above (CANNOT_MOVE_INSIDE, naming them; nothing is changed). The
// report names the moved nodes, with figures "moved" and "max_shift" (model
// units).
// Cost: one inside test and one closest-point query per node, O(n log F).
#pragma once

#include <optional>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct FixExternalParams {
  std::optional<double> epsilon;  // model units; default 1e-3 x mesh bounding-box diagonal
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> FixExternal(const Skeleton& s, const FixExternalParams& p,
                               const SurfaceQuery& surface);

}  // namespace skeletonlab::ops
