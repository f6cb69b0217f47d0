// estimate-radii (docs/architecture.md, "Skeleton-wide"): every given node's
// radius becomes its distance to the closest point of the document's mesh (the
// largest ball centred there that the surface does not cut).
//
// Parameters:
//   nodes  the nodes to update; empty: all nodes.
//
// Works on open meshes too (distance has a meaning without an inside). On a
// closed mesh the report lists the nodes that lie outside it: their new radius
// is a distance from outside (run fix-external first); figure "outside".
// Positions, flags and links are unchanged; figures "changed" and
// "mean_radius" (model units).
//
// Returns NOT_FOUND for unknown nodes and INVALID_ARGUMENT for a node listed
// twice.
// Cost: one closest-point query per node (and an inside test on a closed mesh),
// O(k log F) for k nodes; with all nodes, O(n log F).
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/mesh/surface_query.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct EstimateRadiiParams {
  std::vector<NodeId> nodes;  // empty: all nodes
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> EstimateRadii(const Skeleton& s, const EstimateRadiiParams& p,
                                 const SurfaceQuery& surface);

}  // namespace skeletonlab::ops
