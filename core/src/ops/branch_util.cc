#include "ops/branch_util.h"

#include <algorithm>
#include <set>
#include <string>

#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops::internal {

StatusOr<std::vector<Branch>> SelectBranches(const Skeleton& s, std::span<const Link> references) {
  if (references.empty()) return Branches(s);
  std::vector<Branch> out;
  std::set<Link> seen;
  for (const Link& ref : references) {
    SKL_ASSIGN_OR_RETURN(Branch b, RequireBranch(s, ref));
    if (seen.insert(b.Reference()).second) out.push_back(std::move(b));
  }
  return out;
}

std::size_t BranchPlan::MinimumCount() const {
  std::size_t m = fixed_count;
  for (const Stretch& st : stretches) m += st.required_interior;
  return m;
}

namespace {

Status DuplicateLink(NodeId a, NodeId b) {
  return Status::Internal("branch rewrite would link " + ToString(a) + " and " + ToString(b) +
                          " twice")
      .WithReason("DUPLICATE_LINK")
      .WithNodes({a, b});
}

Status LinkEnds(EditBuilder& b, NodeId x, NodeId y) {
  if (x == y || b.HasLink(x, y)) return DuplicateLink(x, y);
  b.AddLink(x, y);
  return Status::Ok();
}

}  // namespace

Status ReplaceInterior(EditBuilder& b, std::span<const NodeId> chain,
                       std::span<const algo::PolylineSample> samples) {
  SKL_CHECK(chain.size() >= 2);
  const NodeId first = chain.front();
  const NodeId last = chain.back();
  std::span<const NodeId> old = chain.subspan(1, chain.size() - 2);
  const std::size_t q = old.size();
  const std::size_t m = samples.size();
  const std::size_t reuse = std::min(q, m);
  for (std::size_t i = 0; i < reuse; ++i) {
    Node n = b.Get(old[i]);
    n.position = samples[i].position;
    n.radius = samples[i].radius;
    b.SetNode(n);
  }
  if (m < q) {
    for (std::size_t i = m; i < q; ++i) b.RemoveNode(old[i]);
    return LinkEnds(b, m == 0 ? first : old[m - 1], last);
  }
  if (m > q) {
    NodeId prev = q == 0 ? first : old[q - 1];
    // New nodes take the branch's type: that of the interior node they follow,
    // or with no interior left, that of the ends (NewNodeType).
    const std::uint32_t type =
        q == 0 ? NewNodeType(b.Get(first), b.Get(last)) : b.Get(old[q - 1]).type;
    b.RemoveLink(prev, last);
    for (std::size_t i = q; i < m; ++i) {
      NodeId id = b.AddNode(samples[i].position, samples[i].radius, false, type);
      b.AddLink(prev, id);
      prev = id;
    }
    return LinkEnds(b, prev, last);
  }
  return Status::Ok();
}

StatusOr<std::size_t> KeepSubset(EditBuilder& b, std::span<const NodeId> chain,
                                 std::span<const std::size_t> kept) {
  SKL_CHECK(kept.size() >= 2 && kept.front() == 0 && kept.back() == chain.size() - 1);
  std::size_t removed = 0;
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    std::size_t u = kept[k], v = kept[k + 1];
    SKL_CHECK(v > u);
    if (v == u + 1) continue;
    for (std::size_t i = u + 1; i < v; ++i) b.RemoveNode(chain[i]);
    removed += v - u - 1;
    SKL_RETURN_IF_ERROR(LinkEnds(b, chain[u], chain[v]));
  }
  return removed;
}

Status RemoveBranchInto(EditBuilder& b, const Branch& branch, InternalBranchPolicy policy,
                        NodeId* survivor) {
  const std::string name = ToString(branch.Reference());
  switch (branch.kind) {
    case BranchKind::kRing:
      return Status::FailedPrecondition("branch " + name +
                                        " is a ring: it has no end to keep (remove its nodes "
                                        "in node mode to delete the component)")
          .WithReason("RING")
          .WithNodes({branch.front()});
    case BranchKind::kLeafEnding: {
      if (b.Degree(branch.front()) == 1 && b.Degree(branch.back()) == 1)
        return Status::FailedPrecondition(
                   "branch " + name + " joins two leaves (" + ToString(branch.front()) + " and " +
                   ToString(branch.back()) +
                   "): it is a whole component with no branching end to keep (remove its "
                   "nodes in node mode to delete it)")
            .WithReason("WHOLE_COMPONENT")
            .WithNodes({branch.front(), branch.back()});
      // Oriented from its branching end.
      for (std::size_t i = 1; i < branch.nodes.size(); ++i) b.RemoveNode(branch.nodes[i]);
      *survivor = branch.front();
      return Status::Ok();
    }
    case BranchKind::kLooping:
      for (NodeId id : branch.Interior()) b.RemoveNode(id);
      *survivor = branch.front();
      return Status::Ok();
    case BranchKind::kInternal: {
      const Node start = b.Get(branch.front());
      const Node end = b.Get(branch.back());
      for (NodeId id : branch.Interior()) b.RemoveNode(id);
      NodeId keep = start.id, gone = end.id;
      Vec3 position = start.position;
      double radius = start.radius;
      switch (policy) {
        case InternalBranchPolicy::kMergeMidpoint:
          position = 0.5 * (start.position + end.position);
          radius = 0.5 * (start.radius + end.radius);
          break;
        case InternalBranchPolicy::kKeepStart:
          break;
        case InternalBranchPolicy::kKeepEnd:
          keep = end.id;
          gone = start.id;
          position = end.position;
          radius = end.radius;
          break;
      }
      MergeInto(b, keep, gone);
      Node merged = b.Get(keep);
      merged.position = position;
      merged.radius = radius;
      b.SetNode(merged);
      *survivor = keep;
      return Status::Ok();
    }
  }
  return Status::Internal("unknown branch kind");
}

ProtectedRemoval PlanProtectedRemoval(const EditBuilder& b, const Branch& branch,
                                      InternalBranchPolicy policy, const Protection& protect) {
  ProtectedRemoval out;
  out.policy = policy;
  auto guarded = [&](NodeId id) { return IsProtected(b.Get(id), protect); };
  auto check = [&](NodeId id) {
    if (guarded(id)) out.blocked.push_back(id);
  };
  switch (branch.kind) {
    case BranchKind::kRing:
      break;  // RemoveBranchInto refuses it
    case BranchKind::kLeafEnding:
      for (std::size_t i = 1; i < branch.nodes.size(); ++i) check(branch.nodes[i]);
      break;
    case BranchKind::kLooping:
      for (NodeId id : branch.Interior()) check(id);
      break;
    case BranchKind::kInternal: {
      for (NodeId id : branch.Interior()) check(id);
      const bool start = guarded(branch.front()), end = guarded(branch.back());
      if (out.blocked.empty() && policy == InternalBranchPolicy::kMergeMidpoint && start != end)
        out.policy = start ? InternalBranchPolicy::kKeepStart : InternalBranchPolicy::kKeepEnd;
      if (start && out.policy != InternalBranchPolicy::kKeepStart) out.blocked.push_back(branch.front());
      if (end && out.policy != InternalBranchPolicy::kKeepEnd) out.blocked.push_back(branch.back());
      break;
    }
  }
  out.blocked = SortedUnique(std::move(out.blocked));
  return out;
}

Status ProtectedRefusal(const EditBuilder& b, std::span<const NodeId> blocked, const char* what) {
  std::vector<NodeId> ids(blocked.begin(), blocked.end());
  // Locked nodes and nodes of a protected type are named apart: each has its
  // own way out.
  std::vector<NodeId> locked_ids, typed_ids;
  std::vector<std::uint32_t> types;
  for (NodeId id : ids) {
    const Node& n = b.Get(id);
    if (n.locked) {
      locked_ids.push_back(id);
    } else {
      typed_ids.push_back(id);
      types.push_back(n.type);
    }
  }
  std::sort(types.begin(), types.end());
  types.erase(std::unique(types.begin(), types.end()), types.end());
  const bool locked = !locked_ids.empty();
  auto nodes = [](const std::vector<NodeId>& v) {
    return std::string(v.size() == 1 ? "node " : "nodes ") + JoinIds(v);
  };
  std::string message = std::string(what) + " would remove or move ";
  if (locked)
    message += nodes(locked_ids) + ", which " + (locked_ids.size() == 1 ? "is" : "are") +
               " locked (unlock first)";
  if (!typed_ids.empty()) {
    std::string list;
    for (std::uint32_t t : types) list += (list.empty() ? "" : ", ") + std::to_string(t);
    message += std::string(locked ? ", and " : "") + nodes(typed_ids) + ", of protected " +
               (types.size() == 1 ? "type " : "types ") + list +
               " (leave " + (types.size() == 1 ? "that type" : "those types") +
               " out of the protected types to allow this)";
  }
  return Status::FailedPrecondition(message)
      .WithReason(locked ? "NODE_LOCKED" : "NODE_PROTECTED")
      .WithNodes(std::move(ids));
}

}  // namespace skeletonlab::ops::internal
