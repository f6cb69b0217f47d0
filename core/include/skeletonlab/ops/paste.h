// paste (docs/architecture.md, "Node mode"; paper 4.2.3 and fig. 3): inserts a
// clipboard into a skeleton.
//
// Parameters:
//   clipboard    what copy made (from this document or another one).
//   destination  an existing node.
//   rotation     applied about the destination after the translation; default
//                identity (see ops/rotation.h).
// Every clipboard node but the source is added with a new id (in clipboard
// order), at  R (p - source) + destination, with its radius and flag. The source
// is merged into the destination: the destination keeps its position, radius
// and id, and inherits the source's copied links. Flags of nodes that end with a
// degree other than 2 are cleared. The report names the new nodes.
//
// Returns NOT_FOUND for an unknown destination; INVALID_ARGUMENT for a malformed
// clipboard (MALFORMED_CLIPBOARD, see ValidateClipboard) or rotation.
// REQUIRES: nothing; every input is checked. Cost O(clipboard size).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/copy.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/ops/rotation.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct PasteParams {
  Clipboard clipboard;
  NodeId destination{};
  RotationSpec rotation;  // default: identity
};

StatusOr<OpResult> Paste(const Skeleton& s, const PasteParams& p);

}  // namespace skeletonlab::ops
