// remove-spurious (docs/architecture.md, "Branch mode"; paper 4.3.3): removes
// every branch whose two end balls intersect, distance(ends) <
// scale x (r1 + r2), as remove-branch with MERGE_MIDPOINT, shortest first
// (length = sum of its link lengths, ties by reference link), repeated on the
// branches that the removals create or change until none is left.
//
// Candidates are leaf-ending branches with a branching end, and internal
// branches. Looping branches (whose two ends are one node, so the test says
// nothing), rings and chains between two leaves (whole components) are never
// removed.
//
// Parameters:
//   branches  branch references (any link of each). Empty (the default): every
//             branch. With a list, a branch is a candidate while it contains a
//             link of a listed branch (so a branch that a removal lengthens
//             stays one).
//   scale     multiplies the sum of the end radii, >= 0. Default 1 (the balls
//             intersect); 0 removes nothing.
// The report lists the removed branches in removal order (each named by its
// first link that existed before the operation, else by its reference), gives
// removed_branches and removed_nodes, and names the nodes left where they were.
//
// Returns NOT_FOUND (UNKNOWN_NODE, UNKNOWN_BRANCH) for a reference that is not
// a link; INVALID_ARGUMENT (BAD_SCALE) for a negative or non-finite scale.
// REQUIRES: nothing; every input is checked. Cost: O(n + m log m) to find the
// candidates of the whole skeleton (O(length of the listed branches) with a
// list), then per removal O(branch length + the branches at the node that
// remains, each walked once) and a log factor for the queue.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct RemoveSpuriousParams {
  std::vector<Link> branches;  // empty: every branch
  double scale = 1.0;          // x (r1 + r2); >= 0
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> RemoveSpurious(const Skeleton& s, const RemoveSpuriousParams& p);

}  // namespace skeletonlab::ops
