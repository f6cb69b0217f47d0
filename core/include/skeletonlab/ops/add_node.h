// add-node (docs/architecture.md, "Node mode"; paper 4.1): a new node linked to
// an existing anchor node.
//
// Parameters:
//   anchor    the node the new node is linked to. Without an anchor a node can
//             only be added to an empty document (its first, isolated node).
//   position  model units.
//   radius    model units, >= 0. Default: the anchor's radius; required when
//             there is no anchor (an empty document has no scale to derive one).
// The new node gets the document's next id and no articulation flag. The report
// names it.
//
// Returns NOT_FOUND for an unknown anchor; FAILED_PRECONDITION (NOT_EMPTY) for a
// missing anchor in a non-empty document; INVALID_ARGUMENT for a non-finite
// position, a negative or non-finite radius (NON_FINITE, NEGATIVE_RADIUS), or a
// first node without a radius (MISSING_RADIUS).
// REQUIRES: nothing; every input is checked. Cost O(1).
#pragma once

#include <optional>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct AddNodeParams {
  std::optional<NodeId> anchor;  // default: none (only in an empty document)
  Vec3 position = Vec3::Zero();  // model units
  std::optional<double> radius;  // model units; default: the anchor's radius
};

StatusOr<OpResult> AddNode(const Skeleton& s, const AddNodeParams& p);

}  // namespace skeletonlab::ops
