// link (docs/architecture.md, "Node mode"; paper 4.2.4): creates a link between
// two nodes.
//
// Parameters:
//   a, b  two distinct nodes that are not linked (they may be in different
//         components: linking joins them).
// A flagged joint that gains this link stops being a joint and loses its flag
// (part of the edit). The function is LinkNodes because Link names the link type.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT (SAME_NODE) when a == b;
// FAILED_PRECONDITION (ALREADY_LINKED) when they are linked.
// REQUIRES: nothing; every input is checked. Cost O(degree).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct LinkParams {
  NodeId a{};
  NodeId b{};
};

StatusOr<OpResult> LinkNodes(const Skeleton& s, const LinkParams& p);

}  // namespace skeletonlab::ops
