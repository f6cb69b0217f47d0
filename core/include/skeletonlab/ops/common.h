// Helpers shared by operations: parameter checks that produce the standard
// refusals, and edit steps that several operations reuse.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

// NOT_FOUND naming every id of `ids` that is not a node of `s`.
Status RequireNodes(const Skeleton& s, std::span<const NodeId> ids);
// INVALID_ARGUMENT when `ids` is empty or lists a node twice.
Status RequireDistinctNonEmpty(std::span<const NodeId> ids, const char* what);
// INVALID_ARGUMENT (reason SAME_NODE) when a == b, for the two-node operations.
Status RequireDistinctPair(NodeId a, NodeId b, const char* what);
// NOT_FOUND for missing nodes, FAILED_PRECONDITION (NOT_LINKED) when not linked.
Status RequireLinked(const Skeleton& s, NodeId a, NodeId b);
// The branch named by `reference`: any of its links, or its two ends (a
// branch between two non-joints). NOT_FOUND (UNKNOWN_BRANCH) when it is
// neither; INVALID_ARGUMENT (AMBIGUOUS_BRANCH, naming each by its reference)
// for two ends that several parallel branches share. O(branch length), times
// the first end's degree for ends.
StatusOr<Branch> RequireBranch(const Skeleton& s, Link reference);
// INVALID_ARGUMENT when not finite (named `what` in the message).
Status RequireFinite(const Vec3& v, const char* what);
Status RequireFinite(double x, const char* what);

// `ids` sorted, each once (for OpReport::kept and node lists).
std::vector<NodeId> SortedUnique(std::vector<NodeId> ids);

// "3, 5, 8": ids for messages.
std::string JoinIds(std::span<const NodeId> ids);

// The type of a node an operation creates between two nodes `a` and `b`
// (midpoint, a resampled stretch without interior nodes): the type both share,
// else the first one's, unless that is a soma (type 1) and the other is typed:
// a new node between a soma and a dendrite belongs to the dendrite.
std::uint32_t NewNodeType(const Node& a, const Node& b);

// Merges node `b` into node `a` inside `builder`: `a` inherits every link of
// `b` (links that would duplicate an existing link of `a`, or would be the link
// a-b itself, are dropped), then `b` is removed. `a` keeps its type, or takes
// b's when its own is 0, and gains b's tags (up to kMaxTagsPerNode). The
// position and radius of `a` are left to the caller. REQUIRES: a != b, both exist in the builder.
void MergeInto(EditBuilder& builder, NodeId a, NodeId b);

}  // namespace skeletonlab::ops
