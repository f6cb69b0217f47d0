#include "skeletonlab/ops/annotate.h"

#include <functional>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {
namespace {

std::string Count(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " node" : " nodes");
}

// Runs `change` on a copy of each listed node; the nodes whose copy differs
// from the original go into the edit.
StatusOr<OpResult> Annotate(const Skeleton& s, const std::vector<NodeId>& nodes,
                            const std::function<void(Node&)>& change, std::string verb) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(nodes, "nodes"));
  SKL_RETURN_IF_ERROR(RequireNodes(s, nodes));
  EditBuilder b(s);
  OpResult out;
  for (NodeId id : nodes) {
    Node n = s.Get(id);
    change(n);
    if (n == s.Get(id)) continue;
    b.SetNode(n);
    out.report.nodes.push_back(id);
  }
  out.edit = b.Finish();
  out.report.summary = verb + " " + Count(out.report.nodes.size());
  return out;
}

}  // namespace

StatusOr<OpResult> SetType(const Skeleton& s, const SetTypeParams& p) {
  return Annotate(
      s, p.nodes, [&](Node& n) { n.type = p.type; },
      "set type " + std::to_string(p.type) + " on");
}

StatusOr<OpResult> SetTag(const Skeleton& s, const TagParams& p) {
  SKL_RETURN_IF_ERROR(ValidateTag(p.tag));
  if (p.add) {
    SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));
    std::vector<NodeId> full;
    for (NodeId id : p.nodes) {
      const TagSet& t = s.Get(id).tags;
      if (!t.contains(p.tag) && t.size() >= kMaxTagsPerNode) full.push_back(id);
    }
    if (!full.empty())
      return Status::InvalidArgument(std::string(full.size() == 1 ? "node " : "nodes ") +
                                     JoinIds(full) + (full.size() == 1 ? " has " : " have ") +
                                     std::to_string(kMaxTagsPerNode) +
                                     " tags already, the most a node can carry")
          .WithReason("TOO_MANY_TAGS")
          .WithNodes(full);
  }
  return Annotate(
      s, p.nodes,
      [&](Node& n) {
        if (p.add)
          n.tags.insert(p.tag);
        else
          n.tags.erase(p.tag);
      },
      std::string(p.add ? "tagged" : "untagged") + " '" + p.tag + "' on");
}

StatusOr<OpResult> SetLock(const Skeleton& s, const LockParams& p) {
  return Annotate(
      s, p.nodes, [&](Node& n) { n.locked = p.locked; }, p.locked ? "locked" : "unlocked");
}

}  // namespace skeletonlab::ops
