// move (docs/architecture.md, "Node mode"; paper 4.1): translates a set of
// nodes.
//
// Parameters:
//   nodes        the nodes to move (distinct, at least one).
//   translation  model units, added to every node's position.
//   keep_inside  default off. When on, the document's mesh must be closed and
//                every moved node must end strictly inside it (the original
//                tool's "mesh limit"); a node that would end outside refuses the
//                whole move.
//   surface      the document's mesh (nullptr when it has none); only read when
//                keep_inside is on.
// Radii and flags are unchanged. The report names the moved nodes.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for an empty or repeated
// node list or a non-finite translation; FAILED_PRECONDITION with keep_inside
// when there is no mesh (NO_MESH), it is not closed (MESH_NOT_CLOSED), or nodes
// would be outside (WOULD_LEAVE_MESH, naming all of them).
// REQUIRES: `surface`, when given, outlives the call. Cost O(k log k) for k moved
// nodes plus one inside test each; independent of the skeleton's size.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct MoveParams {
  std::vector<NodeId> nodes;
  Vec3 translation = Vec3::Zero();  // model units
  bool keep_inside = false;
};

StatusOr<OpResult> Move(const Skeleton& s, const MoveParams& p, const SurfaceQuery* surface);

}  // namespace skeletonlab::ops
