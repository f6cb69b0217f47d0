// remove-branch (docs/architecture.md, "Branch mode"; paper 4.3.2): removes a
// whole branch.
//
//   leaf-ending  every node but the branching end is removed.
//   internal     the interior nodes are removed and the two branching ends are
//                merged into one node, which inherits the links of both
//                (links that would be duplicates are dropped). Where the merged
//                node lies is `internal_policy`:
//                  MERGE_MIDPOINT  at the midpoint of the ends, radius their mean;
//                                  the start's id survives (default);
//                  KEEP_START      at the start's position and radius, its id;
//                  KEEP_END        at the end's position and radius, its id.
//                "Start" and "end" follow the branch orientation of
//                graph/topology.h: an internal branch starts at its end with
//                the smaller id.
//   looping      the interior nodes are removed; the branching node stays.
// Merging never splits a component, and a leaf-ending or looping branch hangs
// off its branching node, so the number of components never grows.
//
// Parameters:
//   branch           any link of the branch (a branch reference A-B,
//                    docs/architecture.md "Vocabulary").
//   internal_policy  only used for internal branches. Default MERGE_MIDPOINT.
// The report names the removed branch and gives removed_nodes; its nodes are
// the node left where the branch was (branching end or merged node).
//
// Returns NOT_FOUND (UNKNOWN_NODE, UNKNOWN_BRANCH) when the reference is not a
// link; FAILED_PRECONDITION (RING) for a ring, and (WHOLE_COMPONENT) for a
// chain between two leaves: neither has a branching end to keep (node-mode
// `remove` deletes such a component).
// REQUIRES: nothing; every input is checked. Cost O(branch length + degrees of
// the two ends).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

enum class InternalBranchPolicy { kMergeMidpoint, kKeepStart, kKeepEnd };

struct RemoveBranchParams {
  Link branch;  // any link of the branch
  InternalBranchPolicy internal_policy = InternalBranchPolicy::kMergeMidpoint;
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> RemoveBranch(const Skeleton& s, const RemoveBranchParams& p);

}  // namespace skeletonlab::ops
