#include "skeletonlab/ops/set_radius.h"

#include <cmath>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> SetRadius(const Skeleton& s, const SetRadiusParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(p.nodes, "nodes"));
  if (Status st = RequireFinite(p.value, "radius value"); !st.ok())
    return std::move(st).WithNodes(p.nodes);
  if (p.mode == RadiusMode::kScale && p.value < 0)
    return Status::InvalidArgument("a radius scale factor must be >= 0, got " +
                                   std::to_string(p.value))
        .WithReason("NEGATIVE_SCALE")
        .WithNodes(p.nodes);
  SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));

  EditBuilder b(s);
  std::vector<NodeId> negative, non_finite, changed;
  for (NodeId id : p.nodes) {
    double r = s.Get(id).radius;
    switch (p.mode) {
      case RadiusMode::kSet:
        r = p.value;
        break;
      case RadiusMode::kScale:
        r *= p.value;
        break;
      case RadiusMode::kAdd:
        r += p.value;
        break;
    }
    if (!std::isfinite(r)) {
      non_finite.push_back(id);
      continue;
    }
    if (r < 0) {
      negative.push_back(id);
      continue;
    }
    if (r == 0) r = 0.0;  // no negative zero in documents
    if (r != s.Get(id).radius) changed.push_back(id);
    b.SetRadius(id, r);
  }
  if (!non_finite.empty())
    return Status::InvalidArgument("the radius of " +
                                   std::string(non_finite.size() == 1 ? "node " : "nodes ") +
                                   JoinIds(non_finite) + " would not be finite")
        .WithReason("NON_FINITE")
        .WithNodes(non_finite);
  if (!negative.empty())
    return Status::InvalidArgument("the radius of " +
                                   std::string(negative.size() == 1 ? "node " : "nodes ") +
                                   JoinIds(negative) + " would be negative")
        .WithReason("NEGATIVE_RADIUS")
        .WithNodes(negative);

  OpResult out;
  out.edit = b.Finish();
  out.report.summary = "changed the radius of " + std::to_string(changed.size()) +
                       (changed.size() == 1 ? " node" : " nodes");
  out.report.nodes = changed;
  return out;
}

}  // namespace skeletonlab::ops
