// Topology of a skeleton: node kinds, branches, components and loops.
//
// Vocabulary (docs/architecture.md, "Vocabulary"): a leaf has one link, a joint
// two, a branching node three or more, an isolated node none. Articulation is a
// flag on joints, not a kind. A branch is a maximal chain of links whose
// interior nodes are all joints; articulations lie inside branches. Every link
// belongs to exactly one branch, so any link names its branch.
//
// Costs: per-node and per-branch queries are local (O(degree), O(branch
// length)); whole-skeleton queries are O(nodes + links), never quadratic.
#pragma once

#include <cstddef>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab {

enum class NodeKind { kIsolated, kLeaf, kJoint, kBranching };

std::string_view NodeKindName(NodeKind kind);  // "leaf", "joint", ...
NodeKind KindForDegree(std::size_t degree);
// REQUIRES: s.Contains(id).
inline NodeKind KindOf(const Skeleton& s, NodeId id) { return KindForDegree(s.Degree(id)); }

enum class BranchKind {
  kLeafEnding,  // at least one end is a leaf (a chain between two leaves is one branch)
  kInternal,    // both ends are branching nodes, distinct
  kLooping,     // both ends are the same branching node
  kRing,        // the whole component is one cycle of joints
};

std::string_view BranchKindName(BranchKind kind);  // "leaf-ending", "internal", ...

struct Branch {
  // The nodes in chain order, ends included. For a looping branch the first and
  // last entries are the same branching node; for a ring the first node is
  // repeated at the end too (so links are nodes[i]-nodes[i+1] in every case).
  // Orientation: a leaf-ending branch with one leaf starts at its branching
  // (non-leaf) end; otherwise it starts at the end with the smaller id. A ring
  // starts at its smallest id and goes towards its smaller neighbour.
  std::vector<NodeId> nodes;
  BranchKind kind = BranchKind::kLeafEnding;

  NodeId front() const { return nodes.front(); }
  NodeId back() const { return nodes.back(); }
  std::size_t LinkCount() const { return nodes.size() - 1; }
  // The branch reference: its first link.
  Link Reference() const { return MakeLink(nodes[0], nodes[1]); }
  // Interior nodes (all joints): nodes[1 .. size-2].
  std::span<const NodeId> Interior() const {
    return {nodes.data() + 1, nodes.size() - 2};
  }
};

// The branch that contains link a-b, in the orientation described above.
// NOT_FOUND when a or b is not a node or they are not linked. O(branch length).
StatusOr<Branch> BranchOf(const Skeleton& s, NodeId a, NodeId b);
inline StatusOr<Branch> BranchOf(const Skeleton& s, Link l) { return BranchOf(s, l.a, l.b); }

// The branch a user names "a-b": the branch with link a-b, or else the branch
// whose two ends are a and b. NOT_FOUND (UNKNOWN_BRANCH) when it is neither;
// INVALID_ARGUMENT (AMBIGUOUS_BRANCH, naming each by its reference) for two
// ends that several parallel branches share. REQUIRES: a and b exist.
// O(branch length), times a's degree for ends.
StatusOr<Branch> BranchByName(const Skeleton& s, Link name);

// Every branch exactly once, ordered by reference link. O(n + m log m).
std::vector<Branch> Branches(const Skeleton& s);

// Sum of the Euclidean lengths of its links.
double BranchLength(const Skeleton& s, const Branch& b);

struct ComponentLabels {
  std::unordered_map<NodeId, std::uint32_t> label;  // component index per node
  std::size_t count = 0;
};
// Connected components. O(n + m).
ComponentLabels Components(const Skeleton& s);
std::size_t CountComponents(const Skeleton& s);
// Independent cycles: links - nodes + components.
std::size_t CountLoops(const Skeleton& s);

struct KindCounts {
  std::size_t isolated = 0, leaf = 0, joint = 0, branching = 0;
  std::size_t articulation = 0;  // joints with the flag (also counted as joints)
};
KindCounts CountKinds(const Skeleton& s);

struct BranchCounts {
  std::size_t leaf_ending = 0, internal = 0, looping = 0, ring = 0;
  std::size_t total() const { return leaf_ending + internal + looping + ring; }
};
BranchCounts CountBranches(const Skeleton& s);

// Whether `seeds` are all connected to each other in `s`, searching outward
// from all of them at once and stopping as soon as they have met (so the cost is
// about the size of the smaller side when they are not connected). Absent seeds
// are ignored.
bool AreConnected(const Skeleton& s, std::span<const NodeId> seeds);

// Axis-aligned bounding box diagonal of node positions (0 for < 2 nodes).
double BoundingBoxDiagonal(const Skeleton& s);
// Mean radius of all nodes (0 for an empty skeleton).
double MeanRadius(const Skeleton& s);

}  // namespace skeletonlab
