// articulation (docs/architecture.md, "Node mode"; paper 3.1): marks joints as
// articulations (elbows, knees) or clears the mark.
//
// Parameters:
//   nodes  the nodes to change (distinct, at least one).
//   on     true: set the flag, allowed only on joints (exactly two links);
//          false: clear it (any node). Default true.
// Nodes that already hold the requested value are left out of the edit. The
// report names the nodes whose flag changed.
//
// Returns NOT_FOUND for unknown nodes; INVALID_ARGUMENT for an empty or repeated
// node list; FAILED_PRECONDITION (NOT_A_JOINT, naming every listed node that is
// not a joint) when setting the flag.
// REQUIRES: nothing; every input is checked. Cost O(k log k) for k nodes.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct ArticulationParams {
  std::vector<NodeId> nodes;
  bool on = true;
};

StatusOr<OpResult> SetArticulation(const Skeleton& s, const ArticulationParams& p);

}  // namespace skeletonlab::ops
