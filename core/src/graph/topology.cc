#include "skeletonlab/graph/topology.h"
#include "skeletonlab/interrupt.h"

#include <algorithm>
#include <unordered_set>
#include <deque>
#include <limits>
#include <numeric>

#include "internal/seed_search.h"

namespace skeletonlab {

std::string_view NodeKindName(NodeKind kind) {
  switch (kind) {
    case NodeKind::kIsolated: return "isolated";
    case NodeKind::kLeaf: return "leaf";
    case NodeKind::kJoint: return "joint";
    case NodeKind::kBranching: return "branching";
  }
  return "?";
}

NodeKind KindForDegree(std::size_t degree) {
  switch (degree) {
    case 0: return NodeKind::kIsolated;
    case 1: return NodeKind::kLeaf;
    case 2: return NodeKind::kJoint;
    default: return NodeKind::kBranching;
  }
}

std::string_view BranchKindName(BranchKind kind) {
  switch (kind) {
    case BranchKind::kLeafEnding: return "leaf-ending";
    case BranchKind::kInternal: return "internal";
    case BranchKind::kLooping: return "looping";
    case BranchKind::kRing: return "ring";
  }
  return "?";
}

namespace {

// Walks from `from` through `to` and onward while the current node is a joint,
// appending to `out` (which already holds `from`). Stops at a non-joint or when
// it comes back to `stop`. Returns true when it returned to `stop` through joints
// only (a ring).
bool Walk(const Skeleton& s, NodeId from, NodeId to, NodeId stop, std::vector<NodeId>* out) {
  NodeId prev = from;
  NodeId cur = to;
  for (;;) {
    PollInterrupt();
    out->push_back(cur);
    if (cur == stop) return s.Degree(cur) == 2;
    std::span<const NodeId> nb = s.Neighbors(cur);
    if (nb.size() != 2) return false;
    NodeId next = nb[0] == prev ? nb[1] : nb[0];
    prev = cur;
    cur = next;
  }
}

void Orient(const Skeleton& s, Branch* b) {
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
  bool front_leaf = s.Degree(n.front()) == 1;
  bool back_leaf = s.Degree(n.back()) == 1;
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

BranchKind Classify(const Skeleton& s, const std::vector<NodeId>& n) {
  if (s.Degree(n.front()) == 1 || s.Degree(n.back()) == 1) return BranchKind::kLeafEnding;
  if (n.front() == n.back()) return BranchKind::kLooping;
  return BranchKind::kInternal;
}

}  // namespace

StatusOr<Branch> BranchOf(const Skeleton& s, NodeId a, NodeId b) {
  if (!s.Contains(a) || !s.Contains(b))
    return Status::NotFound("node " + ToString(s.Contains(a) ? b : a) + " does not exist")
        .WithNodes({s.Contains(a) ? b : a});
  if (!s.HasLink(a, b))
    return Status::NotFound("no branch " + ToString(a) + "-" + ToString(b) +
                            ": the nodes are not linked")
        .WithReason("NOT_LINKED")
        .WithNodes({a, b});
  Branch br;
  // Forward from a through b.
  std::vector<NodeId> fwd{a};
  if (s.Degree(a) == 2) {
    if (Walk(s, a, b, a, &fwd)) {
      br.kind = BranchKind::kRing;
      br.nodes = std::move(fwd);
      Orient(s, &br);
      return br;
    }
  } else {
    Walk(s, a, b, a, &fwd);
  }
  // fwd = a, b, ..., end1 (end1 may be a for a looping branch).
  if (s.Degree(a) == 2 && fwd.back() != a) {
    // Extend backwards from a away from b.
    std::span<const NodeId> nb = s.Neighbors(a);
    NodeId other = nb[0] == b ? nb[1] : nb[0];
    std::vector<NodeId> bwd{a};
    Walk(s, a, other, fwd.back(), &bwd);
    // bwd = a, other, ..., end0. Result: reverse(bwd) + fwd[1..].
    std::reverse(bwd.begin(), bwd.end());
    bwd.insert(bwd.end(), fwd.begin() + 1, fwd.end());
    br.nodes = std::move(bwd);
  } else {
    br.nodes = std::move(fwd);
  }
  br.kind = Classify(s, br.nodes);
  Orient(s, &br);
  return br;
}

std::vector<Branch> Branches(const Skeleton& s) {
  std::vector<Branch> out;
  std::unordered_map<NodeId, bool> joint_seen;  // joints already inside a branch
  joint_seen.reserve(s.NodeCount());
  auto mark = [&](const Branch& b) {
    for (std::size_t i = 1; i + 1 < b.nodes.size(); ++i) joint_seen[b.nodes[i]] = true;
    if (b.kind == BranchKind::kRing) joint_seen[b.nodes[0]] = true;
  };
  // Branches start at non-joints. A looping branch or a branch between two
  // non-joints is found from both ends; keep it once (by its reference link).
  std::unordered_map<Link, bool, LinkHash> taken;
  s.ForEachNode([&](const Node& n) {
    std::span<const NodeId> nb = s.Neighbors(n.id);
    if (nb.size() == 2) return;
    for (NodeId next : nb) {
      std::vector<NodeId> chain{n.id};
      Walk(s, n.id, next, n.id, &chain);
      Branch b;
      b.nodes = std::move(chain);
      b.kind = Classify(s, b.nodes);
      Orient(s, &b);
      // Identify by the smallest-in-order pair of its two end links.
      Link key = std::min(MakeLink(b.nodes[0], b.nodes[1]),
                          MakeLink(b.nodes[b.nodes.size() - 1], b.nodes[b.nodes.size() - 2]));
      if (taken.emplace(key, true).second) {
        mark(b);
        out.push_back(std::move(b));
      }
    }
  });
  // Rings: joints not yet covered.
  s.ForEachNode([&](const Node& n) {
    if (s.Degree(n.id) != 2 || joint_seen.count(n.id)) return;
    std::span<const NodeId> nb = s.Neighbors(n.id);
    StatusOr<Branch> b = BranchOf(s, n.id, nb[0]);
    SKL_CHECK(b.ok() && b->kind == BranchKind::kRing);
    mark(*b);
    out.push_back(std::move(b).value());
  });
  std::sort(out.begin(), out.end(),
            [](const Branch& x, const Branch& y) { return x.Reference() < y.Reference(); });
  return out;
}

double BranchLength(const Skeleton& s, const Branch& b) {
  double len = 0;
  for (std::size_t i = 0; i + 1 < b.nodes.size(); ++i)
    len += (s.Get(b.nodes[i + 1]).position - s.Get(b.nodes[i]).position).norm();
  return len;
}

ComponentLabels Components(const Skeleton& s) {
  ComponentLabels c;
  c.label.reserve(s.NodeCount());
  std::vector<NodeId> stack;
  s.ForEachNode([&](const Node& n) {
    if (c.label.count(n.id)) return;
    std::uint32_t lab = static_cast<std::uint32_t>(c.count++);
    c.label.emplace(n.id, lab);
    stack.push_back(n.id);
    while (!stack.empty()) {
      PollInterrupt();
      NodeId cur = stack.back();
      stack.pop_back();
      for (NodeId nb : s.Neighbors(cur))
        if (c.label.emplace(nb, lab).second) stack.push_back(nb);
    }
  });
  return c;
}

std::size_t CountComponents(const Skeleton& s) { return Components(s).count; }

std::size_t CountLoops(const Skeleton& s) {
  return s.LinkCount() + CountComponents(s) - s.NodeCount();
}

KindCounts CountKinds(const Skeleton& s) {
  KindCounts k;
  s.ForEachNode([&](const Node& n) {
    switch (KindOf(s, n.id)) {
      case NodeKind::kIsolated: ++k.isolated; break;
      case NodeKind::kLeaf: ++k.leaf; break;
      case NodeKind::kJoint:
        ++k.joint;
        if (n.articulation) ++k.articulation;
        break;
      case NodeKind::kBranching: ++k.branching; break;
    }
  });
  return k;
}

BranchCounts CountBranches(const Skeleton& s) {
  BranchCounts c;
  for (const Branch& b : Branches(s)) {
    switch (b.kind) {
      case BranchKind::kLeafEnding: ++c.leaf_ending; break;
      case BranchKind::kInternal: ++c.internal; break;
      case BranchKind::kLooping: ++c.looping; break;
      case BranchKind::kRing: ++c.ring; break;
    }
  }
  return c;
}

bool AreConnected(const Skeleton& s, std::span<const NodeId> seeds_in) {
  std::vector<NodeId> seeds;
  std::unordered_set<NodeId> seen;
  for (NodeId n : seeds_in)
    if (s.Contains(n) && seen.insert(n).second) seeds.push_back(n);
  if (seeds.size() < 2) return true;
  auto groups = internal::SeedGroups(seeds, [&](NodeId n, auto&& visit) {
    for (NodeId nb : s.Neighbors(n)) visit(nb);
  });
  return internal::CountGroups(groups) == 1;
}

double BoundingBoxDiagonal(const Skeleton& s) {
  if (s.NodeCount() < 2) return 0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  s.ForEachNode([&](const Node& n) {
    lo = lo.cwiseMin(n.position);
    hi = hi.cwiseMax(n.position);
  });
  return (hi - lo).norm();
}

double MeanRadius(const Skeleton& s) {
  if (s.empty()) return 0;
  double sum = 0;
  s.ForEachNode([&](const Node& n) { sum += n.radius; });
  return sum / static_cast<double>(s.NodeCount());
}

}  // namespace skeletonlab
