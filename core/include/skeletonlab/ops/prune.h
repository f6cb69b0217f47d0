// prune (docs/architecture.md, "Branch mode"; paper 4.3.1): shortens a
// leaf-ending branch by removing its leaf; the next node of the branch becomes
// the leaf (a branch of one link disappears, and its branching end loses that
// link).
//
// Parameters:
//   branch  any link of a leaf-ending branch.
//   leaf    which leaf to remove. Needed only to choose between the two ends of
//           a chain between two leaves (a whole component); default for such a
//           chain: its end with the larger id. For a branch with one leaf it may
//           be given and must be that leaf.
// The edit's removed node is the leaf; the report's `nodes` hold the node that
// was next to it (the new leaf, or the branching end when the branch had one
// link) and `removed_nodes` is 1.
//
// Returns NOT_FOUND (UNKNOWN_NODE, UNKNOWN_BRANCH) when the reference is not a
// link; FAILED_PRECONDITION (NOT_LEAF_ENDING) for an internal, looping or ring
// branch, naming its ends; INVALID_ARGUMENT (NOT_A_LEAF_OF_BRANCH) when `leaf`
// is not a leaf end of the branch.
// REQUIRES: nothing; every input is checked. Cost O(branch length).
#pragma once

#include <optional>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct PruneParams {
  Link branch;                 // any link of the branch
  std::optional<NodeId> leaf;  // see above
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> Prune(const Skeleton& s, const PruneParams& p);

}  // namespace skeletonlab::ops
