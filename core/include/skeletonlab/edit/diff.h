// The edit that turns one skeleton into another (for restoring an old
// revision as a new one).
#pragma once

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab {

// An edit with Apply(Diff(from, to), from-copy) == to (node for node, link for
// link; next_id becomes the larger of the two). O(n + m) of both skeletons.
Edit Diff(const Skeleton& from, const Skeleton& to);

}  // namespace skeletonlab
