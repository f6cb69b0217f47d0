// midpoint (docs/architecture.md, "Node mode"; paper 4.2.1): a new node halfway
// along the link a-b.
//
// Parameters:
//   a, b  two linked nodes, in either order.
// The new node m (the next id, no flag) is placed at (a + b) / 2 with the mean of
// the two radii; the link a-b is replaced by a-m and m-b, so a and b keep their
// kinds and flags. The report names m.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT (SAME_NODE) when a == b;
// FAILED_PRECONDITION (NOT_LINKED) when they are not linked.
// REQUIRES: nothing; every input is checked. Cost O(degree).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct MidpointParams {
  NodeId a{};
  NodeId b{};
};

StatusOr<OpResult> Midpoint(const Skeleton& s, const MidpointParams& p);

}  // namespace skeletonlab::ops
