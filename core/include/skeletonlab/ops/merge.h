// merge (docs/architecture.md, "Node mode"; paper 4.2.4): node b is merged into
// node a.
//
// Parameters:
//   a, b      two distinct nodes that are not linked (they may be in different
//             components: merging joins them).
//   position  MIDPOINT (default): a moves to (a + b) / 2 and takes the mean
//             radius; KEEP_A: a keeps its position and radius.
// a inherits every link of b (a link to a common neighbour is kept once), then b
// is removed; this may create a looping branch. Flags of nodes left with a
// degree other than 2 are cleared. The report names a and b.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT (SAME_NODE) when a == b;
// FAILED_PRECONDITION (ALREADY_LINKED) when they are linked.
// REQUIRES: nothing; every input is checked. Cost O(degree of a + degree of b).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

enum class MergePosition { kMidpoint, kKeepA };

struct MergeParams {
  NodeId a{};
  NodeId b{};
  MergePosition position = MergePosition::kMidpoint;
};

StatusOr<OpResult> Merge(const Skeleton& s, const MergeParams& p);

}  // namespace skeletonlab::ops
