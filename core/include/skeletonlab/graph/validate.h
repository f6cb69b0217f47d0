// The skeleton invariant checker, run after every mutation in tests.
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// OK when: every link is listed from both ends, no link is listed twice, there
// are no self-links and no links to missing nodes, positions are finite, radii
// are finite and >= 0, the articulation flag is set only on joints, the link
// count matches, and every id is below next_id(). Otherwise INTERNAL (a broken
// invariant is a bug) naming the first offending nodes. O(n + m).
Status Validate(const Skeleton& s);

}  // namespace skeletonlab
