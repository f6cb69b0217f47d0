// The paper's rule that no operation may increase the number of components,
// checked locally for an edit before it is applied.
#pragma once

#include "skeletonlab/edit/edit.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab {

// OK when applying `e` to `s` leaves every component of `s` in one piece (it
// may join components or remove whole ones). Otherwise FAILED_PRECONDITION with
// reason WOULD_SPLIT naming one node on each side of the cut. Searches outward
// from the ends of the removed links only, and stops as soon as they meet, so a
// local edit costs about the size of the smaller side of any cut.
// REQUIRES: CheckApplicable(s, e) is OK.
Status CheckNoSplit(const Skeleton& s, const Edit& e);

}  // namespace skeletonlab
