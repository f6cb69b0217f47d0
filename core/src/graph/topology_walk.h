// Internal: the branch walker behind BranchOf and Branches (graph/topology.h),
// for any graph view, so that the operations that read a skeleton while they
// edit it (an EditBuilder) find exactly the branches, in exactly the
// orientation, that BranchOf gives on a Skeleton. A branch's orientation is its
// identity (its reference link), so there is one walker only.
//
// A "graph view" is any type with Degree, Neighbors and HasLink as Skeleton has
// them (Neighbors returning std::span<const NodeId>).
#pragma once

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

#include "skeletonlab/graph/topology.h"
#include "skeletonlab/interrupt.h"
#include "skeletonlab/status.h"

namespace skeletonlab::internal {

// Walks from `from` through `to` and onward while the current node is a joint,
// appending to `out` (which already holds `from`). Stops at a non-joint or when
// it comes back to `stop`. Returns true when it returned to `stop` and `stop` is
// a joint (a ring).
template <typename Graph>
bool WalkChain(const Graph& g, NodeId from, NodeId to, NodeId stop, std::vector<NodeId>* out) {
  NodeId prev = from;
  NodeId cur = to;
  for (;;) {
    PollInterrupt();
    out->push_back(cur);
    if (cur == stop) return g.Degree(cur) == 2;
    std::span<const NodeId> nb = g.Neighbors(cur);
    if (nb.size() != 2) return false;
    NodeId next = nb[0] == prev ? nb[1] : nb[0];
    prev = cur;
    cur = next;
  }
}

// The kind of a chain of nodes between two non-joints (not a ring).
template <typename Graph>
BranchKind ClassifyChain(const Graph& g, const std::vector<NodeId>& n) {
  if (g.Degree(n.front()) == 1 || g.Degree(n.back()) == 1) return BranchKind::kLeafEnding;
  if (n.front() == n.back()) return BranchKind::kLooping;
  return BranchKind::kInternal;
}

// Puts `b` (its kind set) in the orientation of graph/topology.h's Branch.
template <typename Graph>
void OrientBranch(const Graph& g, Branch* b) {
  std::vector<NodeId>& n = b->nodes;
  if (b->kind == BranchKind::kRing) {
    // n is a closed walk with n.front() == n.back(). Rotate to the smallest id.
    n.pop_back();
    auto min_it = std::min_element(n.begin(), n.end());
    std::rotate(n.begin(), min_it, n.end());
    if (n.size() > 2 && n.back() < n[1]) std::reverse(n.begin() + 1, n.end());
    n.push_back(n.front());
    return;
  }
  bool front_leaf = g.Degree(n.front()) == 1;
  bool back_leaf = g.Degree(n.back()) == 1;
  bool flip;
  if (front_leaf != back_leaf) {
    flip = front_leaf;  // start at the branching end
  } else if (n.front() != n.back()) {
    flip = n.back() < n.front();
  } else {
    // Looping: start and end at the branching node; go towards the smaller neighbour.
    flip = n.size() > 2 && n[n.size() - 2] < n[1];
  }
  if (flip) std::reverse(n.begin(), n.end());
}

// The branch from the non-joint `start` through its neighbour `next`, oriented.
template <typename Graph>
Branch BranchFromEnd(const Graph& g, NodeId start, NodeId next) {
  Branch b;
  b.nodes.push_back(start);
  WalkChain(g, start, next, start, &b.nodes);
  b.kind = ClassifyChain(g, b.nodes);
  OrientBranch(g, &b);
  return b;
}

// The branch through the link a-b, oriented. REQUIRES: g.HasLink(a, b).
// O(branch length).
template <typename Graph>
Branch WalkBranch(const Graph& g, NodeId a, NodeId b) {
  SKL_CHECK(g.HasLink(a, b));
  Branch br;
  // Forward from a through b: fwd = a, b, ..., end1 (end1 may be a for a
  // looping branch, or a again through joints only for a ring).
  std::vector<NodeId> fwd{a};
  if (WalkChain(g, a, b, a, &fwd)) {
    br.kind = BranchKind::kRing;
    br.nodes = std::move(fwd);
    OrientBranch(g, &br);
    return br;
  }
  if (g.Degree(a) == 2 && fwd.back() != a) {
    // Extend backwards from a away from b.
    std::span<const NodeId> nb = g.Neighbors(a);
    NodeId other = nb[0] == b ? nb[1] : nb[0];
    std::vector<NodeId> bwd{a};
    WalkChain(g, a, other, fwd.back(), &bwd);
    // bwd = a, other, ..., end0. Result: reverse(bwd) + fwd[1..].
    std::reverse(bwd.begin(), bwd.end());
    bwd.insert(bwd.end(), fwd.begin() + 1, fwd.end());
    br.nodes = std::move(bwd);
  } else {
    br.nodes = std::move(fwd);
  }
  br.kind = ClassifyChain(g, br.nodes);
  OrientBranch(g, &br);
  return br;
}

}  // namespace skeletonlab::internal
