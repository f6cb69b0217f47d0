// smooth (docs/architecture.md, "Branch mode"): Laplacian smoothing of the
// joints of branches, and optionally of their radii (algo/laplacian.h).
//
// Each iteration moves every free joint towards the mean of its two
// neighbours by `strength`. Ends (leaves, branching nodes) and articulations
// never move; a ring has no ends, so all its joints move unless they are
// articulations. Branches with no free joint (fewer than three nodes, or only
// articulations inside) are left as they are while the others are smoothed.
// Links never change.
//
// Parameters:
//   branches    branch references (any link of each; several links of one
//               branch name it once). Empty (the default): every branch.
//   iterations  1 .. kMaxSmoothIterations. Default 3.
//   strength    (0, 1]: the fraction of the way to the neighbours' mean moved
//               per iteration. Default 0.5.
//   radii       also smooth the radii of the free joints. Default off.
// The report gives branches, moved_nodes and max_shift (model units, the
// largest distance a node moved).
//
// Returns NOT_FOUND (UNKNOWN_NODE, UNKNOWN_BRANCH) for a reference that is not
// a link; INVALID_ARGUMENT (BAD_ITERATIONS, BAD_STRENGTH) for values out of
// range or not finite.
// REQUIRES: nothing; every input is checked. Cost O(iterations x length of the
// selected branches), O(n + m log m) more to list every branch.
#pragma once

#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

inline constexpr int kMaxSmoothIterations = 10'000;

struct SmoothParams {
  std::vector<Link> branches;  // empty: every branch
  int iterations = 3;          // 1 .. kMaxSmoothIterations
  double strength = 0.5;       // (0, 1]
  bool radii = false;          // also smooth radii
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> Smooth(const Skeleton& s, const SmoothParams& p);

}  // namespace skeletonlab::ops
