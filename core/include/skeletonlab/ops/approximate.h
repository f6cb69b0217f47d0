// approximate (docs/architecture.md, "Branch mode"; paper 4.3.5): lowers the
// number of nodes of branches by keeping a subset of their original nodes
// (unlike resample, no node moves and no node is added).
//
// Each branch is cut at its fixed nodes (its ends, its articulations, its
// protected nodes (`protect`: locked, somas by default) and tagged nodes, both
// listed in the report's kept, and for a ring without articulations its
// first node), which are always kept; each
// stretch between two of them is simplified on its own with `method`:
//   DOUGLAS_PEUCKER  keeps the node farthest from the chord of its stretch while
//                    that distance exceeds `tolerance`, recursively.
//   RADIUS_DISTANCE  walks the stretch and drops every node whose distance to
//                    the last kept node is below scale x (sum of their radii).
// Where dropping every interior node would create a self-link or a duplicate
// link (a looping branch, a ring, an internal branch whose ends another branch
// links directly, a cycle with two fixed nodes), the nodes the topology needs
// are kept too, farthest from the chord first.
//
// Parameters:
//   branches   branch references (any link of each; several links of one
//              branch name it once). Empty (the default): every branch.
//   method     DOUGLAS_PEUCKER (default) or RADIUS_DISTANCE.
//   tolerance  DOUGLAS_PEUCKER, model units, >= 0. Default (unset):
//              kDefaultToleranceRadiusFraction x the mean radius of each
//              branch's nodes; for a branch whose radii are all 0,
//              kDefaultToleranceLengthFraction x its length.
//   scale      RADIUS_DISTANCE, >= 0. Default 1 (the balls overlap).
// The report gives branches, nodes_before and nodes_after (distinct nodes of
// the selected branches) and removed_nodes.
//
// Returns NOT_FOUND (UNKNOWN_NODE, UNKNOWN_BRANCH) for a reference that is not
// a link; INVALID_ARGUMENT (BAD_TOLERANCE, BAD_SCALE) for a negative or
// non-finite value.
// REQUIRES: nothing; every input is checked. Cost: RADIUS_DISTANCE O(length of
// the selected branches); DOUGLAS_PEUCKER O(L log L) typical, O(L^2) worst case
// per stretch of L nodes; O(n + m log m) more to list every branch.
#pragma once

#include <optional>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

enum class ApproximateMethod { kDouglasPeucker, kRadiusDistance };

inline constexpr double kDefaultToleranceRadiusFraction = 0.5;
inline constexpr double kDefaultToleranceLengthFraction = 0.01;

struct ApproximateParams {
  std::vector<Link> branches;  // empty: every branch
  ApproximateMethod method = ApproximateMethod::kDouglasPeucker;
  std::optional<double> tolerance;  // DOUGLAS_PEUCKER, model units; default see above
  double scale = 1.0;               // RADIUS_DISTANCE
  Protection protect;               // protected nodes are fixed nodes too
};

StatusOr<OpResult> Approximate(const Skeleton& s, const ApproximateParams& p);

}  // namespace skeletonlab::ops
