#include "skeletonlab/ops/remove_nodes.h"

#include <algorithm>
#include <unordered_set>

#include "skeletonlab/edit/connectivity.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

namespace {

// The nodes of the branch that leaves branching node `x` through its neighbour
// `first`, up to and including a leaf, or empty when that branch does not end
// in a leaf (it reaches another branching node, or comes back to `x`).
std::vector<NodeId> LeafEndingTail(const EditBuilder& b, NodeId x, NodeId first) {
  std::vector<NodeId> path;
  NodeId prev = x, cur = first;
  while (cur != x && b.Degree(cur) == 2) {
    path.push_back(cur);
    std::span<const NodeId> nb = b.Neighbors(cur);
    NodeId next = nb[0] == prev ? nb[1] : nb[0];
    prev = cur;
    cur = next;
  }
  if (cur == x || b.Degree(cur) != 1) return {};
  path.push_back(cur);
  return path;
}

Status NotANeighbor(NodeId x, NodeId to) {
  return Status::FailedPrecondition("cannot transfer the links of branching node " + ToString(x) +
                                    " to node " + ToString(to) +
                                    ", which is not one of its neighbours")
      .WithReason("NOT_A_NEIGHBOR")
      .WithNodes({x, to});
}

}  // namespace

StatusOr<OpResult> RemoveNodes(const Skeleton& s, const RemoveNodesParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(p.nodes, "nodes to remove"));
  SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));
  const bool transfer = p.branching.kind == BranchingPolicy::Kind::kTransfer;
  if (transfer) SKL_RETURN_IF_ERROR(RequireNodes(s, std::span<const NodeId>(&p.branching.to, 1)));

  EditBuilder b(s);
  std::vector<NodeId> removed;   // in removal order
  std::vector<NodeId> detached;  // branching nodes removed with DETACH
  for (NodeId id : p.nodes) {
    if (!b.Contains(id)) continue;  // part of a leaf-ending branch removed earlier
    std::size_t degree = b.Degree(id);
    if (degree <= 1) {
      b.RemoveNode(id);
      removed.push_back(id);
    } else if (degree == 2) {
      NodeId n1 = b.Neighbors(id)[0], n2 = b.Neighbors(id)[1];
      b.RemoveNode(id);
      if (!b.HasLink(n1, n2)) b.AddLink(n1, n2);
      removed.push_back(id);
    } else if (transfer) {
      if (!b.HasLink(id, p.branching.to)) return NotANeighbor(id, p.branching.to);
      MergeInto(b, p.branching.to, id);
      removed.push_back(id);
    } else {
      std::vector<NodeId> neighbors(b.Neighbors(id).begin(), b.Neighbors(id).end());
      std::vector<NodeId> tails;
      for (NodeId n : neighbors) {
        std::vector<NodeId> tail = LeafEndingTail(b, id, n);
        tails.insert(tails.end(), tail.begin(), tail.end());
      }
      b.RemoveNode(id);
      removed.push_back(id);
      for (NodeId t : tails) {
        b.RemoveNode(t);
        removed.push_back(t);
      }
      detached.push_back(id);
    }
  }

  OpResult out;
  out.edit = b.Finish();
  if (Status st = CheckNoSplit(s, out.edit); !st.ok()) {
    if (detached.empty()) return st;
    std::vector<NodeId> named = detached;
    std::unordered_set<NodeId> in_named(named.begin(), named.end());
    for (NodeId n : st.nodes())
      if (in_named.insert(n).second) named.push_back(n);
    std::string advice;
    if (detached.size() == 1) {
      std::vector<NodeId> neighbors(s.Neighbors(detached[0]).begin(),
                                    s.Neighbors(detached[0]).end());
      std::sort(neighbors.begin(), neighbors.end());
      advice = "remove branching node " + ToString(detached[0]) +
               " with TRANSFER to one of its neighbours (" + JoinIds(neighbors) + ") instead";
    } else {
      advice = "remove them with TRANSFER to a neighbour instead";
    }
    return Status::FailedPrecondition(
               std::string(detached.size() == 1 ? "removing branching node "
                                                : "removing branching nodes ") +
               JoinIds(detached) + " with DETACH would split the skeleton into more components" +
               (st.nodes().size() == 2 ? " (nodes " + ToString(st.nodes()[0]) + " and " +
                                             ToString(st.nodes()[1]) + " would be disconnected)"
                                       : std::string()) +
               "; " + advice)
        .WithReason("WOULD_SPLIT")
        .WithNodes(named);
  }
  out.report.summary =
      "removed " + std::to_string(removed.size()) + (removed.size() == 1 ? " node" : " nodes");
  out.report.nodes = removed;
  out.report.values = {{"removed_nodes", static_cast<double>(removed.size())}};
  return out;
}

}  // namespace skeletonlab::ops
