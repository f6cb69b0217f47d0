// cleanup-clusters (docs/architecture.md, "Branch mode"): thins the clusters of
// nodes crowded around branching nodes, the usual debris of automatic
// extraction.
//
// From every branching node B, each of its branches is walked outward; the
// joints met while they are crowded around B, distance(B, joint) < scale x
// (r_B + r_joint), are removed (the walk stops at the first joint that is not
// crowded, and at articulations, which are never removed), and the branch is
// relinked past them. Branch ends (leaves, branching nodes) are never removed,
// and neither is any node that the topology needs to avoid a self-link or a
// duplicate link (a looping branch keeps two interior nodes, an internal
// branch whose ends another branch links directly keeps one). Positions and
// radii of the remaining nodes do not change.
//
// Parameters:
//   scale  multiplies r_B + r_joint, >= 0. Default 0.85; 0 removes nothing.
// The report gives removed_nodes and names the branching nodes whose clusters
// were thinned.
//
// Returns INVALID_ARGUMENT (BAD_SCALE) for a negative or non-finite scale.
// REQUIRES: nothing; every input is checked. Cost O(n + m log m).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct CleanupClustersParams {
  double scale = 0.85;  // x (r_B + r_joint); >= 0
  Protection protect;  // locked nodes and these types are kept as they are (listed in kept)
};

StatusOr<OpResult> CleanupClusters(const Skeleton& s, const CleanupClustersParams& p);

}  // namespace skeletonlab::ops
