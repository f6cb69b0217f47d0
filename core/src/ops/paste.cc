#include "skeletonlab/ops/paste.h"

#include <unordered_map>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Paste(const Skeleton& s, const PasteParams& p) {
  SKL_RETURN_IF_ERROR(ValidateClipboard(p.clipboard));
  StatusOr<Eigen::Quaterniond> q = ResolveRotation(p.rotation);
  if (!q.ok()) return std::move(q).status().WithNodes({p.destination});
  SKL_RETURN_IF_ERROR(RequireNodes(s, std::span<const NodeId>(&p.destination, 1)));
  const Eigen::Matrix3d rot = q->toRotationMatrix();

  const Clipboard& c = p.clipboard;
  Vec3 source_position = Vec3::Zero();
  for (const Node& n : c.nodes)
    if (n.id == c.source) source_position = n.position;
  const Vec3 destination = s.Get(p.destination).position;

  EditBuilder b(s);
  std::unordered_map<NodeId, NodeId> new_id;
  new_id.reserve(c.nodes.size());
  new_id.emplace(c.source, p.destination);
  std::vector<NodeId> added;
  for (const Node& n : c.nodes) {
    if (n.id == c.source) continue;
    Vec3 position = rot * (n.position - source_position) + destination;
    if (!position.allFinite())
      return Status::InvalidArgument("pasted node " + ToString(n.id) +
                                     " would land on a non-finite position")
          .WithReason("NON_FINITE")
          .WithNodes({p.destination});
    NodeId id = b.AddNode(position, n.radius, n.articulation, n.type);
    if (!n.tags.empty() || n.locked) {  // copied as they are, lock included
      Node pasted = b.Get(id);
      pasted.tags = n.tags;
      pasted.locked = n.locked;
      b.SetNode(pasted);
    }
    new_id.emplace(n.id, id);
    added.push_back(id);
  }
  for (const Link& l : c.links) b.AddLink(new_id.at(l.a), new_id.at(l.b));

  OpResult out;
  out.edit = b.Finish();
  out.report.summary = "pasted " + std::to_string(added.size()) +
                       (added.size() == 1 ? " node" : " nodes") + " at node " +
                       ToString(p.destination);
  out.report.nodes = added;
  out.report.values = {{"pasted_nodes", static_cast<double>(added.size())}};
  return out;
}

}  // namespace skeletonlab::ops
