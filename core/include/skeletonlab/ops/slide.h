// slide (docs/architecture.md, "Node mode"; paper 4.2.1): a constrained move of
// a joint along the segment between its two neighbours.
//
// Parameters:
//   joint  a node with exactly two links.
//   t      in [0, 1]: the joint moves to (1 - t) * lo + t * hi, where lo is the
//          neighbour with the smaller id and hi the other one (t = 0 puts the
//          joint on lo, t = 0.5 at the midpoint).
// Radius and articulation flag are unchanged. The report names the joint.
//
// Returns NOT_FOUND for an unknown node; FAILED_PRECONDITION (NOT_A_JOINT) when
// it does not have exactly two links; INVALID_ARGUMENT when t is not finite
// (NON_FINITE) or outside [0, 1] (OUT_OF_RANGE).
// REQUIRES: nothing; every input is checked. Cost O(1).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct SlideParams {
  NodeId joint{};
  double t = 0.5;  // dimensionless, in [0, 1]
};

StatusOr<OpResult> Slide(const Skeleton& s, const SlideParams& p);

}  // namespace skeletonlab::ops
