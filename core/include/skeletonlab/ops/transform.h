// transform (docs/architecture.md, "Node mode"; paper 4.1): a rigid motion of a
// set of nodes.
//
// Every node's position p becomes  R (p - pivot) + pivot + translation.
// Parameters:
//   nodes        the nodes to move (distinct, at least one).
//   rotation     R, axis + angle (radians) or quaternion (w, x, y, z), see
//                ops/rotation.h. Default: identity.
//   pivot        model units. Default: the centroid of the nodes' positions.
//   translation  model units. Default: zero.
// Radii and flags are unchanged (the motion is rigid). The report names the
// nodes and gives the pivot used (pivot_x, pivot_y, pivot_z).
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for an empty or repeated
// node list, a non-finite pivot or translation, or a malformed rotation
// (NON_FINITE, ZERO_AXIS, ZERO_QUATERNION).
// REQUIRES: nothing; every input is checked. Cost O(k log k) for k nodes.
#pragma once

#include <optional>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/ops/rotation.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct TransformParams {
  std::vector<NodeId> nodes;
  RotationSpec rotation;            // default: identity
  std::optional<Vec3> pivot;        // model units; default: centroid of `nodes`
  Vec3 translation = Vec3::Zero();  // model units
};

StatusOr<OpResult> Transform(const Skeleton& s, const TransformParams& p);

}  // namespace skeletonlab::ops
