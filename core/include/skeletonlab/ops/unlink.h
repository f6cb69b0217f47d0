// unlink (docs/architecture.md, "Node mode"; paper 4.2.4): breaks the link
// between two nodes, unless that would increase the number of components.
//
// Parameters:
//   a, b  two linked nodes, in either order.
// Flags of nodes left with a degree other than 2 are cleared (part of the edit).
// The function is UnlinkNodes, matching LinkNodes.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT (SAME_NODE) when a == b;
// FAILED_PRECONDITION (NOT_LINKED) when they are not linked, (WOULD_SPLIT, naming
// a and b) when no other path joins them.
// REQUIRES: nothing; every input is checked. Cost: a search outward from a and b
// that stops as soon as they meet, about the size of the smaller side of a cut.
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct UnlinkParams {
  NodeId a{};
  NodeId b{};
};

StatusOr<OpResult> UnlinkNodes(const Skeleton& s, const UnlinkParams& p);

}  // namespace skeletonlab::ops
