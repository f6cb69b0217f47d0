#include "skeletonlab/ops/copy.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

namespace {

Status Malformed(const std::string& what, std::vector<NodeId> nodes) {
  return Status::InvalidArgument("malformed clipboard: " + what)
      .WithReason("MALFORMED_CLIPBOARD")
      .WithNodes(std::move(nodes));
}

}  // namespace

StatusOr<Clipboard> Copy(const Skeleton& s, const CopyParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(p.nodes, "nodes to copy"));
  SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));
  std::unordered_set<NodeId> in(p.nodes.begin(), p.nodes.end());
  if (!in.count(p.source))
    return Status::InvalidArgument("the source node " + ToString(p.source) +
                                   " is not one of the copied nodes")
        .WithReason("SOURCE_NOT_COPIED")
        .WithNodes({p.source});

  // The induced subgraph must be connected: search from the source inside it.
  std::unordered_set<NodeId> reached{p.source};
  std::vector<NodeId> stack{p.source};
  while (!stack.empty()) {
    NodeId cur = stack.back();
    stack.pop_back();
    for (NodeId n : s.Neighbors(cur))
      if (in.count(n) && reached.insert(n).second) stack.push_back(n);
  }
  if (reached.size() != in.size()) {
    std::vector<NodeId> apart;
    for (NodeId id : p.nodes)
      if (!reached.count(id)) apart.push_back(id);
    std::sort(apart.begin(), apart.end());
    return Status::FailedPrecondition("the copied nodes are not connected: " +
                                      std::string(apart.size() == 1 ? "node " : "nodes ") +
                                      JoinIds(apart) + " cannot be reached from the source " +
                                      ToString(p.source) + " through copied nodes")
        .WithReason("NOT_CONNECTED")
        .WithNodes(apart);
  }

  Clipboard c;
  c.source = p.source;
  c.nodes.reserve(p.nodes.size());
  for (NodeId id : p.nodes) {
    c.nodes.push_back(s.Get(id));
    for (NodeId n : s.Neighbors(id))
      if (id < n && in.count(n)) c.links.push_back(Link{id, n});
  }
  std::sort(c.nodes.begin(), c.nodes.end(),
            [](const Node& x, const Node& y) { return x.id < y.id; });
  std::sort(c.links.begin(), c.links.end());
  return c;
}

Status ValidateClipboard(const Clipboard& c) {
  if (c.nodes.empty())
    return Status::InvalidArgument("the clipboard is empty").WithReason("CLIPBOARD_EMPTY");
  std::unordered_map<NodeId, std::vector<NodeId>> adjacency;
  for (const Node& n : c.nodes) {
    if (!adjacency.try_emplace(n.id).second)
      return Malformed("node " + ToString(n.id) + " is listed twice", {n.id});
    if (Status st = ValidateNodeValues(n); !st.ok())
      return Malformed("node " + ToString(n.id) + ": " + st.message(), {n.id});
  }
  if (!adjacency.count(c.source))
    return Malformed("the source node " + ToString(c.source) + " is not in it", {c.source});
  std::unordered_set<Link, LinkHash> seen;
  for (const Link& l : c.links) {
    if (!(l.a < l.b))
      return Malformed("link " + ToString(l) + " is a self-link or not ordered", {l.a, l.b});
    if (!adjacency.count(l.a) || !adjacency.count(l.b))
      return Malformed("link " + ToString(l) + " names a node that is not in it", {l.a, l.b});
    if (!seen.insert(l).second)
      return Malformed("link " + ToString(l) + " is listed twice", {l.a, l.b});
    adjacency[l.a].push_back(l.b);
    adjacency[l.b].push_back(l.a);
  }
  std::unordered_set<NodeId> reached{c.source};
  std::vector<NodeId> stack{c.source};
  while (!stack.empty()) {
    NodeId cur = stack.back();
    stack.pop_back();
    for (NodeId n : adjacency[cur])
      if (reached.insert(n).second) stack.push_back(n);
  }
  if (reached.size() != c.nodes.size()) {
    std::vector<NodeId> apart;
    for (const Node& n : c.nodes)
      if (!reached.count(n.id)) apart.push_back(n.id);
    std::sort(apart.begin(), apart.end());
    return Malformed("nodes " + JoinIds(apart) + " are not connected to the source", apart);
  }
  return Status::Ok();
}

}  // namespace skeletonlab::ops
