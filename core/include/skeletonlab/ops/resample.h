// resample (docs/architecture.md, "Branch mode"; paper 4.3.4): gives branches a
// new number of nodes, spread uniformly by arc length, with positions and radii
// interpolated from the original nodes.
//
// A branch is cut at its fixed nodes (its ends, its articulations, and for a
// ring without articulations its first node, which anchors it); fixed nodes
// keep their id, position and radius, and each stretch between two of them is
// resampled on its own, the new nodes shared out among the stretches so that
// the spacing is as even as possible. Along the original polyline
// (curve POLYLINE) every new node lies on the branch as it was, so
// super-sampling keeps its shape exactly; with curve CATMULL_ROM the nodes lie
// on the centripetal Catmull-Rom curve through the original nodes (smooth, and
// through every original node), which joins the stretches with a continuous
// tangent. The interior nodes of a stretch keep their ids in chain order as far
// as they go (moved to their new place); the rest are removed or added.
//
// The minimum count of a branch is its number of distinct ends plus its
// articulations (paper 4.3.4), raised where the topology needs interior nodes:
// a looping branch or a ring keeps at least 3 nodes, a ring with two fixed
// nodes and a looping branch with one articulation at least one node between
// them, and an internal branch whose ends are linked already (by another
// branch) at least one interior node. Node counts are of distinct nodes (the
// branching node of a looping branch counts once).
//
// Parameters:
//   branches    branch references (any link of each; several links of one
//               branch name it once). Empty (the default): every branch.
//   mode        COUNT (default), SPACING or PERCENTAGE:
//     count       the number of nodes each branch gets, >= its minimum;
//     spacing     model units, > 0: each stretch gets round(length / spacing)
//                 links (at least its minimum);
//     percentage  percent of each branch's current node count, > 0; the count
//                 is rounded and raised to the branch's minimum.
//   curve       POLYLINE (default) or CATMULL_ROM, see above.
// The report gives branches, nodes_before and nodes_after (distinct nodes of
// the resampled branches).
//
// Returns NOT_FOUND (UNKNOWN_NODE, UNKNOWN_BRANCH) for a reference that is not
// a link; INVALID_ARGUMENT (BAD_COUNT) for a count below a branch's minimum,
// naming that branch's fixed nodes, (BAD_SPACING, BAD_PERCENTAGE) for a
// parameter that is not finite and positive; RESOURCE_EXHAUSTED
// (TOO_MANY_NODES) when the result would exceed kMaxResampleNodes new nodes.
// REQUIRES: nothing; every input is checked. Cost O(length of the selected
// branches + nodes created), O(n + m log m) more to list every branch.
#pragma once

#include <cstdint>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

enum class ResampleMode { kCount, kSpacing, kPercentage };
enum class ResampleCurve { kPolyline, kCatmullRom };

// Largest number of nodes one resample may place on its branches in total.
inline constexpr std::int64_t kMaxResampleNodes = 10'000'000;

struct ResampleParams {
  std::vector<Link> branches;  // empty: every branch
  ResampleMode mode = ResampleMode::kCount;
  std::int64_t count = 0;   // kCount: nodes per branch
  double spacing = 0;       // kSpacing: model units
  double percentage = 100;  // kPercentage: percent of the current count
  ResampleCurve curve = ResampleCurve::kPolyline;
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> Resample(const Skeleton& s, const ResampleParams& p);

}  // namespace skeletonlab::ops
