// remove (docs/architecture.md, "Node mode"; paper 4.2.2): removes nodes, as a
// sequence of single removals in the order given, atomic as a whole.
//
// Each step looks at the node's links at that point of the sequence:
//   isolated  removed.
//   leaf      removed.
//   joint     removed, and its two neighbours linked (if not linked already).
//   branching DETACH: its links are deleted and every leaf-ending branch
//             attached to it is removed whole (joints up to and including the
//             leaf); internal and looping branches stay and lose this end.
//             TRANSFER(to): every link moves to `to`, which must be a neighbour
//             at that step; `to` keeps its position and radius.
// A listed node already removed by an earlier step (part of a leaf-ending branch)
// is skipped. Flags of nodes left with a degree other than 2 are cleared. The
// report names every removed node.
//
// Returns NOT_FOUND for unknown nodes or an unknown `to`; INVALID_ARGUMENT for an
// empty or repeated node list; FAILED_PRECONDITION (NOT_A_NEIGHBOR) when `to` is
// not a neighbour of a branching node removed with TRANSFER, (WOULD_SPLIT,
// suggesting TRANSFER) when the rest would split into more components.
// REQUIRES: nothing; every input is checked. Cost: O(1) for a leaf or a joint;
// O(degree + length of its branches) for a branching node.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct BranchingPolicy {
  enum class Kind { kDetach, kTransfer };
  Kind kind = Kind::kDetach;
  NodeId to{};  // kTransfer: the neighbour that receives the links

  static BranchingPolicy Detach() { return {}; }
  static BranchingPolicy Transfer(NodeId to) { return {Kind::kTransfer, to}; }
};

struct RemoveNodesParams {
  std::vector<NodeId> nodes;  // removed in this order
  BranchingPolicy branching;  // for every branching node; default DETACH
};

StatusOr<OpResult> RemoveNodes(const Skeleton& s, const RemoveNodesParams& p);

}  // namespace skeletonlab::ops
