// pose (docs/architecture.md, "Skeleton-wide"; paper 4.4.4): rotates the end
// part of a leaf-ending branch rigidly about a pivot, keeping the distances and
// relative positions of the nodes in between (posing a limb about its
// articulations).
//
// With the branch running from its branching end N_0 to its leaf N_n and the
// chosen node N_i (an articulation or the leaf), the pivot N_l is the nearest
// articulation between N_i and the branching end (l < i), else the branching
// end itself (l = 0). Every node beyond the pivot, N_{l+1} .. N_n, is rotated
// about the pivot's position; the pivot and everything on the other side stay.
// So choosing a hand (the leaf) swings it about the wrist or elbow, choosing the
// elbow swings the whole forearm and hand about the shoulder. For a chain
// between two leaves (a whole component), choosing one leaf treats the other
// end as the fixed end. Radii, flags and links are unchanged.
//
// Parameters:
//   node      an articulation or a leaf.
//   rotation  ops/rotation.h (axis + angle in radians, or quaternion).
//             Default identity.
// The report names the pivot in `nodes` and gives moved_nodes and pivot_x,
// pivot_y, pivot_z.
//
// Returns NOT_FOUND (UNKNOWN_NODE) for an unknown node; FAILED_PRECONDITION
// (NOT_ARTICULATION_OR_LEAF) for a joint without the flag, a branching or an
// isolated node, (NOT_LEAF_ENDING) for an articulation of a branch with no
// leaf, naming the branch's ends, (NO_BRANCHING_END) for an articulation of a
// chain between two leaves (no side is the fixed one), naming both leaves;
// INVALID_ARGUMENT for a malformed rotation (NON_FINITE, ZERO_AXIS,
// ZERO_QUATERNION).
// REQUIRES: nothing; every input is checked. Cost O(branch length).
#pragma once

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/ops/op_result.h"
#include "skeletonlab/ops/rotation.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct PoseParams {
  NodeId node{};          // an articulation or a leaf
  RotationSpec rotation;  // default: identity
};

StatusOr<OpResult> Pose(const Skeleton& s, const PoseParams& p);

}  // namespace skeletonlab::ops
