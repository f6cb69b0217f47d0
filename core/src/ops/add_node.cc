#include "skeletonlab/ops/add_node.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> AddNode(const Skeleton& s, const AddNodeParams& p) {
  SKL_RETURN_IF_ERROR(RequireFinite(p.position, "position"));
  double radius = 0;
  if (p.anchor) {
    NodeId anchor = *p.anchor;
    SKL_RETURN_IF_ERROR(RequireNodes(s, std::span<const NodeId>(&anchor, 1)));
    radius = p.radius.value_or(s.Get(anchor).radius);
  } else {
    if (!s.empty())
      return Status::FailedPrecondition(
                 "a new node needs an anchor to link to unless the document is empty")
          .WithReason("NOT_EMPTY");
    if (!p.radius)
      return Status::InvalidArgument("the first node of a document needs a radius")
          .WithReason("MISSING_RADIUS");
    radius = *p.radius;
  }
  SKL_RETURN_IF_ERROR(RequireFinite(radius, "radius"));
  if (radius < 0)
    return Status::InvalidArgument("radius " + std::to_string(radius) + " is negative")
        .WithReason("NEGATIVE_RADIUS");

  EditBuilder b(s);
  // The new node belongs to its anchor's branch: it takes the anchor's type.
  const std::uint32_t type = p.anchor ? s.Get(*p.anchor).type : kUndefinedType;
  NodeId id = b.AddNode(p.position, radius == 0 ? 0.0 : radius, false, type);
  if (p.anchor) b.AddLink(*p.anchor, id);
  OpResult out;
  out.edit = b.Finish();
  out.report.summary = "added node " + ToString(id) +
                       (p.anchor ? " linked to node " + ToString(*p.anchor) : std::string());
  out.report.nodes = {id};
  return out;
}

}  // namespace skeletonlab::ops
