#include "skeletonlab/graph/topology.h"
#include "skeletonlab/interrupt.h"

#include <algorithm>
#include <unordered_set>
#include <deque>
#include <limits>
#include <numeric>
#include <span>
#include <unordered_map>
#include <vector>

#include "graph/topology_walk.h"
#include "internal/dense_id_index.h"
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

StatusOr<Branch> BranchOf(const Skeleton& s, NodeId a, NodeId b) {
  if (!s.Contains(a) || !s.Contains(b))
    return Status::NotFound("node " + ToString(s.Contains(a) ? b : a) + " does not exist")
        .WithNodes({s.Contains(a) ? b : a});
  if (!s.HasLink(a, b))
    return Status::NotFound("no branch " + ToString(a) + "-" + ToString(b) +
                            ": the nodes are not linked")
        .WithReason("NOT_LINKED")
        .WithNodes({a, b});
  return internal::WalkBranch(s, a, b);
}

StatusOr<Branch> BranchByName(const Skeleton& s, Link name) {
  if (s.HasLink(name.a, name.b)) return internal::WalkBranch(s, name.a, name.b);
  std::vector<Branch> found;
  if (name.a != name.b && s.Degree(name.a) != 2 && s.Degree(name.b) != 2)
    for (NodeId next : s.Neighbors(name.a)) {
      Branch b = internal::BranchFromEnd(s, name.a, next);
      if ((b.front() == name.a && b.back() == name.b) ||
          (b.front() == name.b && b.back() == name.a))
        found.push_back(std::move(b));
    }
  if (found.size() == 1) return std::move(found.front());
  if (found.size() > 1) {
    std::string names;
    for (const Branch& b : found) names += (names.empty() ? "" : ", ") + ToString(b.Reference());
    return Status::InvalidArgument("nodes " + ToString(name.a) + " and " + ToString(name.b) +
                                   " are the ends of " + std::to_string(found.size()) +
                                   " branches: name one by a link of it (" + names + ")")
        .WithReason("AMBIGUOUS_BRANCH")
        .WithNodes({name.a, name.b});
  }
  return Status::NotFound("no branch " + ToString(name.a) + "-" + ToString(name.b) + ": nodes " +
                          ToString(name.a) + " and " + ToString(name.b) +
                          " are neither linked nor the two ends of a branch")
      .WithReason("UNKNOWN_BRANCH")
      .WithNodes({name.a, name.b});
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
      Branch b = internal::BranchFromEnd(s, n.id, next);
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

namespace {

// The skeleton as arrays, for counts over the whole graph: node k (in slot
// order) and its neighbours' indices, with no hash map built per node (ids map
// to indices through internal/dense_id_index.h).
class DenseGraph {
 public:
  explicit DenseGraph(const Skeleton& s) : n_(s.NodeCount()) {
    std::uint64_t max_id = 0;
    s.ForEachNode([&](const Node& node) { max_id = std::max(max_id, Value(node.id)); });
    internal::DenseIdIndex<> ids(max_id, n_);
    std::uint32_t k = 0;
    s.ForEachNode([&](const Node& node) { ids.Insert(Value(node.id), k++); });
    auto index = [&](NodeId id) { return ids.Find(Value(id)); };
    offsets_.assign(n_ + 1, 0);
    s.ForEachLink([&](Link l) {
      ++offsets_[index(l.a) + 1];
      ++offsets_[index(l.b) + 1];
    });
    for (std::size_t i = 0; i < n_; ++i) offsets_[i + 1] += offsets_[i];
    adj_.resize(offsets_[n_]);
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    s.ForEachLink([&](Link l) {
      std::uint32_t a = index(l.a), b = index(l.b);
      adj_[fill[a]++] = b;
      adj_[fill[b]++] = a;
    });
  }
  std::uint32_t size() const { return static_cast<std::uint32_t>(n_); }
  std::uint32_t Degree(std::uint32_t k) const { return offsets_[k + 1] - offsets_[k]; }
  std::span<const std::uint32_t> Neighbors(std::uint32_t k) const {
    return {adj_.data() + offsets_[k], Degree(k)};
  }

 private:
  std::size_t n_;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> adj_;
};

}  // namespace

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

std::size_t CountComponents(const Skeleton& s) {
  // Union-find on arrays (DenseGraph): no label map.
  const DenseGraph g(s);
  std::vector<std::uint32_t> parent(g.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  std::size_t components = g.size();
  for (std::uint32_t u = 0; u < g.size(); ++u) {
    if ((u & 1023) == 0) PollInterrupt();
    for (std::uint32_t v : g.Neighbors(u)) {
      if (v < u) continue;
      std::uint32_t a = root(u), b = root(v);
      if (a == b) continue;
      parent[std::max(a, b)] = std::min(a, b);
      --components;
    }
  }
  return components;
}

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
  // Counted on arrays (DenseGraph): no branch is built. A chain is walked from
  // each of its non-joint ends, and counted from the end whose first link is
  // the smaller (from the smaller end when both first links are the one link
  // the chain is); joints the walks did not reach are on rings.
  BranchCounts c;
  const DenseGraph g(s);
  std::vector<char> seen(g.size(), 0);
  for (std::uint32_t u = 0; u < g.size(); ++u) {
    if ((u & 1023) == 0) PollInterrupt();
    if (g.Degree(u) == 2) continue;
    for (std::uint32_t v : g.Neighbors(u)) {
      std::uint32_t prev = u, cur = v;
      while (g.Degree(cur) == 2) {
        seen[cur] = 1;
        std::span<const std::uint32_t> nb = g.Neighbors(cur);
        std::uint32_t next = nb[0] == prev ? nb[1] : nb[0];
        prev = cur;
        cur = next;
      }
      const std::pair<std::uint32_t, std::uint32_t> first{std::min(u, v), std::max(u, v)};
      const std::pair<std::uint32_t, std::uint32_t> last{std::min(cur, prev), std::max(cur, prev)};
      if (!(first < last || (first == last && u < cur))) continue;
      if (g.Degree(u) == 1 || g.Degree(cur) == 1) ++c.leaf_ending;
      else if (u == cur) ++c.looping;
      else ++c.internal;
    }
  }
  for (std::uint32_t j = 0; j < g.size(); ++j) {
    if (g.Degree(j) != 2 || seen[j]) continue;
    ++c.ring;
    std::uint32_t prev = j, cur = g.Neighbors(j)[0];
    seen[j] = 1;
    while (cur != j) {
      seen[cur] = 1;
      std::span<const std::uint32_t> nb = g.Neighbors(cur);
      std::uint32_t next = nb[0] == prev ? nb[1] : nb[0];
      prev = cur;
      cur = next;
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
