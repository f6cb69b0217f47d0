// Internal to the branch-mode operations: branch walking over any graph view
// (a Skeleton, or an EditBuilder while an operation is under way), splitting a
// branch into the stretches between its fixed nodes, and the edit steps that
// rewrite such a stretch.
//
// A "graph view" is any type with Contains, Get, Neighbors, Degree and HasLink
// as Skeleton has them; EditBuilder is one, so an operation that changes
// topology step by step (remove-spurious) reads the current state without
// copying the skeleton.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <unordered_set>
#include <vector>

#include "graph/topology_walk.h"
#include "skeletonlab/algo/polyline.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/remove_branch.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops::internal {

// ---------------------------------------------------------------------------
// Branch walking: graph/topology's walker (graph/topology_walk.h), the one
// BranchOf uses, so a branch read from an EditBuilder has exactly the nodes and
// orientation BranchOf gives on a Skeleton.

// The branch through the link a-b of `g`. REQUIRES: g.HasLink(a, b).
using skeletonlab::internal::WalkBranch;

// Whether the branch's ends are the same node or it is a ring (its node list
// repeats its first node at the end).
inline bool IsClosed(const Branch& b) {
  return b.kind == BranchKind::kRing || b.kind == BranchKind::kLooping;
}

// Number of distinct nodes of the branch.
inline std::size_t DistinctCount(const Branch& b) {
  return IsClosed(b) ? b.nodes.size() - 1 : b.nodes.size();
}

// Counts the distinct nodes of several branches: interior nodes belong to one
// branch only, ends may be shared (and are counted once).
class BranchNodeTally {
 public:
  void Add(const Branch& b) {
    if (b.kind == BranchKind::kRing) {
      interior_ += b.nodes.size() - 1;
      return;
    }
    ends_.insert(b.front());
    ends_.insert(b.back());
    interior_ += b.nodes.size() - 2;
  }
  std::size_t count() const { return ends_.size() + interior_; }

 private:
  std::unordered_set<NodeId> ends_;
  std::size_t interior_ = 0;
};

// ---------------------------------------------------------------------------
// Branch selection.

// The branches named by `references` (any link of each), each once, in the
// order given; or every branch of `s` (ordered by reference link) when
// `references` is empty. NOT_FOUND for a reference that is not a link.
// O(total length of the selected branches), or O(n + m log m) for all.
StatusOr<std::vector<Branch>> SelectBranches(const Skeleton& s, std::span<const Link> references);

// ---------------------------------------------------------------------------
// Stretches between fixed nodes.

// A branch cut at its fixed nodes: its ends (a ring has none), its
// articulations, and for a ring without articulations its first node as an
// anchor. The operations that resample, approximate or clean a branch work
// stretch by stretch and never move or drop a fixed node.
struct BranchPlan {
  // The branch's nodes in chain order; closed branches repeat their first node
  // at the end. A ring with articulations starts at its first articulation.
  std::vector<NodeId> nodes;
  struct Stretch {
    std::size_t begin = 0, end = 0;  // indices into `nodes` of two consecutive fixed nodes
    // Interior nodes this stretch must keep so that the result has no self-link
    // and no duplicate link: 2 when it starts and ends at the same node, 1 when
    // linking its ends directly would duplicate a link, else 0.
    std::size_t required_interior = 0;
    std::size_t interior() const { return end - begin - 1; }
  };
  std::vector<Stretch> stretches;
  std::size_t node_count = 0;   // distinct nodes
  std::size_t fixed_count = 0;  // distinct fixed nodes
  std::vector<NodeId> fixed;    // the distinct fixed nodes, in chain order
  // The interior nodes that are fixed only because they are protected (locked
  // or of a protected type) or tagged: what the operation's report lists as
  // kept.
  std::vector<NodeId> protected_interior;

  // The fewest distinct nodes the branch can keep: fixed plus required.
  std::size_t MinimumCount() const;
  std::span<const NodeId> StretchNodes(const Stretch& st) const {
    return {nodes.data() + st.begin, st.end - st.begin + 1};
  }
};

// Plans `branch`, whose nodes must all exist in `g` with the branch's links.
// `g` is consulted for the articulation flags and, for an internal branch
// without articulations, for a link between its two ends that another branch
// (or an earlier step of the same operation) makes. With `protect`, protected
// nodes (IsProtected) and tagged nodes are fixed nodes too: a tag marks a
// place on the skeleton, which resampling or simplifying must not move or
// drop.
template <typename Graph>
BranchPlan PlanBranch(const Graph& g, const Branch& branch, const Protection* protect = nullptr);

// Positions and radii of `nodes` in `g`.
template <typename Graph>
void Geometry(const Graph& g, std::span<const NodeId> nodes, std::vector<algo::Point>* points,
              std::vector<double>* radii) {
  points->clear();
  radii->clear();
  points->reserve(nodes.size());
  radii->reserve(nodes.size());
  for (NodeId id : nodes) {
    const Node& n = g.Get(id);
    points->push_back(n.position);
    radii->push_back(n.radius);
  }
}

// ---------------------------------------------------------------------------
// Edit steps on one stretch `chain` (its two fixed ends included) of a branch.

// Gives the stretch the interior `samples` (in chain order): the stretch's
// existing interior nodes are reused in order (moved to the new values), extra
// ones are removed, missing ones added, and the links rewired. Returns INTERNAL
// if the result would link two nodes that are linked already (a planning bug).
Status ReplaceInterior(EditBuilder& b, std::span<const NodeId> chain,
                       std::span<const algo::PolylineSample> samples);

// Keeps the stretch's nodes at the local indices `kept` (sorted, including 0
// and chain.size() - 1) and removes the others, linking the kept ones in order.
// Returns the number of removed nodes, or INTERNAL as above.
StatusOr<std::size_t> KeepSubset(EditBuilder& b, std::span<const NodeId> chain,
                                 std::span<const std::size_t> kept);

// ---------------------------------------------------------------------------
// Branch removal (remove-branch, remove-spurious).

// Removes `branch` (as currently in `b`) following remove-branch
// (docs/architecture.md, "Branch mode") and stores in `survivor` the node that
// remains where the branch was attached (the branching end, or the merged
// node). FAILED_PRECONDITION (RING) for a ring and (WHOLE_COMPONENT) for a
// chain between two leaves.
Status RemoveBranchInto(EditBuilder& b, const Branch& branch, InternalBranchPolicy policy,
                        NodeId* survivor);

// Protection of a branch removal: the policy to remove `branch` with and the
// protected nodes (IsProtected under `protect`) that the removal would still
// remove or move (`blocked`, empty when the removal may go ahead). An internal
// branch removed with MERGE_MIDPOINT whose one end only is protected (and no
// interior node) merges into that end instead (KEEP_START or KEEP_END), so
// that the protected end stays where it is.
struct ProtectedRemoval {
  InternalBranchPolicy policy = InternalBranchPolicy::kMergeMidpoint;
  std::vector<NodeId> blocked;
};
ProtectedRemoval PlanProtectedRemoval(const EditBuilder& b, const Branch& branch,
                                      InternalBranchPolicy policy, const Protection& protect);

// The refusal of an explicit removal that `blocked` (non-empty) stops:
// FAILED_PRECONDITION, reason NODE_LOCKED when one of them is locked, else
// NODE_PROTECTED (a protected type), naming them; `what` is the operation
// ("remove-branch").
Status ProtectedRefusal(const EditBuilder& b, std::span<const NodeId> blocked, const char* what);

// ---------------------------------------------------------------------------

template <typename Graph>
BranchPlan PlanBranch(const Graph& g, const Branch& branch, const Protection* protect) {
  auto is_protected = [&](NodeId id) {
    const Node& n = g.Get(id);
    return protect != nullptr && (IsProtected(n, *protect) || !n.tags.empty());
  };
  auto is_fixed = [&](NodeId id) { return g.Get(id).articulation || is_protected(id); };
  BranchPlan plan;
  plan.nodes = branch.nodes;
  const bool closed = IsClosed(branch);
  plan.node_count = DistinctCount(branch);
  std::vector<NodeId>& n = plan.nodes;
  if (branch.kind == BranchKind::kRing) {
    // Start at the first articulation, if any, so that the anchor is a fixed node.
    n.pop_back();
    auto it = std::find_if(n.begin(), n.end(), is_fixed);
    if (it != n.end()) std::rotate(n.begin(), it, n.end());
    n.push_back(n.front());
  }
  std::vector<std::size_t> fixed_idx{0};
  for (std::size_t i = 1; i + 1 < n.size(); ++i) {
    if (!is_fixed(n[i])) continue;
    fixed_idx.push_back(i);
    if (!g.Get(n[i]).articulation) plan.protected_interior.push_back(n[i]);
  }
  fixed_idx.push_back(n.size() - 1);
  for (std::size_t k = 0; k + 1 < fixed_idx.size(); ++k) {
    BranchPlan::Stretch st;
    st.begin = fixed_idx[k];
    st.end = fixed_idx[k + 1];
    plan.stretches.push_back(st);
  }
  for (std::size_t k = 0; k < fixed_idx.size(); ++k) {
    if (closed && k + 1 == fixed_idx.size()) break;  // the first node again
    plan.fixed.push_back(n[fixed_idx[k]]);
  }
  plan.fixed_count = plan.fixed.size();

  auto& sts = plan.stretches;
  for (auto& st : sts)
    if (n[st.begin] == n[st.end]) st.required_interior = 2;
  if (closed && sts.size() == 2) {
    // Two fixed nodes on a cycle: both stretches join the same pair; one of them
    // (the one with more interior nodes now) must keep a node.
    std::size_t pick = sts[1].interior() > sts[0].interior() ? 1 : 0;
    sts[pick].required_interior = std::max<std::size_t>(sts[pick].required_interior, 1);
  }
  if (branch.kind == BranchKind::kInternal && sts.size() == 1 && sts[0].interior() > 0 &&
      g.HasLink(n.front(), n.back()))
    sts[0].required_interior = 1;
  return plan;
}

}  // namespace skeletonlab::ops::internal
