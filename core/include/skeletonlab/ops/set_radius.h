// set-radius (docs/architecture.md, "Node mode"; paper 4.1): changes the ball
// radius of a set of nodes.
//
// Parameters:
//   nodes  the nodes to change (distinct, at least one).
//   mode   SET: r = value (model units); SCALE: r = r * value (a factor >= 0);
//          ADD: r = r + value (model units, may be negative). Default SET.
//   value  see mode.
// Every resulting radius must be finite and >= 0, or nothing changes. The
// report names the nodes whose radius changed.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for an empty or repeated
// node list, a non-finite value (NON_FINITE), a negative SCALE factor
// (NEGATIVE_SCALE), or a result that is negative or not finite
// (NEGATIVE_RADIUS / NON_FINITE, naming those nodes).
// REQUIRES: nothing; every input is checked. Cost O(k log k) for k nodes.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

enum class RadiusMode { kSet, kScale, kAdd };

struct SetRadiusParams {
  std::vector<NodeId> nodes;
  RadiusMode mode = RadiusMode::kSet;
  double value = 0;  // model units (SET, ADD) or a dimensionless factor (SCALE)
};

StatusOr<OpResult> SetRadius(const Skeleton& s, const SetRadiusParams& p);

}  // namespace skeletonlab::ops
