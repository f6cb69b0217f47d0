#include "skeletonlab/ops/estimate_radii.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> EstimateRadii(const Skeleton& s, const EstimateRadiiParams& p,
                                 const SurfaceQuery& surface) {
  std::vector<NodeId> nodes = p.nodes;
  if (nodes.empty()) {
    nodes = s.SortedIds();
  } else {
    SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(nodes, "nodes"));
    SKL_RETURN_IF_ERROR(RequireNodes(s, nodes));
  }
  EditBuilder b(s);
  std::vector<NodeId> outside;
  double sum = 0;
  const bool closed = surface.IsClosed();
  std::vector<NodeId> kept;
  for (NodeId id : nodes) {
    const Vec3& position = s.Get(id).position;
    if (IsProtected(s.Get(id), p.protect)) {
      kept.push_back(id);
      continue;
    }
    double r = surface.Closest(position).distance;
    if (!std::isfinite(r))
      return Status::Internal("the distance to the mesh of node " + ToString(id) + " is not finite")
          .WithNodes({id});
    b.SetRadius(id, r);
    sum += r;
    if (closed && !surface.IsInside(position)) outside.push_back(id);
  }
  OpResult out;
  out.edit = b.Finish();
  const std::size_t changed = out.edit.changed_nodes.size();
  const std::size_t estimated = nodes.size() - kept.size();
  out.report.summary = "estimated " + std::to_string(estimated) +
                       (estimated == 1 ? " radius" : " radii") + " from the mesh";
  if (!kept.empty())
    out.report.summary += "; kept " + std::to_string(kept.size()) +
                          (kept.size() == 1 ? " protected node" : " protected nodes");
  if (!outside.empty())
    out.report.summary += "; " + std::to_string(outside.size()) +
                          (outside.size() == 1 ? " node is" : " nodes are") + " outside it";
  out.report.nodes = outside;
  out.report.kept = std::move(kept);
  out.report.values = {{"changed", static_cast<double>(changed)},
                       {"mean_radius", estimated == 0 ? 0.0 : sum / double(estimated)},
                       {"outside", static_cast<double>(outside.size())}};
  return out;
}

}  // namespace skeletonlab::ops
