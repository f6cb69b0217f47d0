// transform-all (docs/architecture.md, "Skeleton-wide"): moves the whole
// skeleton by a similarity, e.g. to align it to a mesh by hand (paper task A6).
//
// Every node's position p becomes  pivot + scale R (p - pivot) + translation,
// and its radius  scale x radius (the balls scale with the skeleton). Links
// and flags are unchanged. An empty skeleton gives an empty edit.
//
// Parameters:
//   rotation     R, ops/rotation.h (axis + angle in radians, or quaternion).
//                Default identity.
//   translation  model units. Default zero.
//   scale        uniform scale factor, finite and > 0. Default 1.
//   pivot        model units, the fixed point of rotation and scale. Default:
//                the centroid of all node positions.
// The report gives moved_nodes and pivot_x, pivot_y, pivot_z.
//
// Returns INVALID_ARGUMENT for a malformed rotation (NON_FINITE, ZERO_AXIS,
// ZERO_QUATERNION), a non-finite translation or pivot (NON_FINITE), a scale that
// is not finite and positive (BAD_SCALE), and (NON_FINITE_RESULT) when a
// resulting coordinate or radius would overflow, naming those nodes.
// REQUIRES: nothing; every input is checked. Cost O(n).
#pragma once

#include <optional>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/ops/rotation.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct TransformAllParams {
  RotationSpec rotation;            // default: identity
  Vec3 translation = Vec3::Zero();  // model units
  double scale = 1.0;               // uniform, > 0
  std::optional<Vec3> pivot;        // model units; default: centroid of all nodes
};

StatusOr<OpResult> TransformAll(const Skeleton& s, const TransformAllParams& p);

}  // namespace skeletonlab::ops
