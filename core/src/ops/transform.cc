#include "skeletonlab/ops/transform.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Transform(const Skeleton& s, const TransformParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(p.nodes, "nodes to transform"));
  if (Status st = RequireFinite(p.translation, "translation"); !st.ok())
    return std::move(st).WithNodes(p.nodes);
  if (p.pivot) {
    if (Status st = RequireFinite(*p.pivot, "pivot"); !st.ok())
      return std::move(st).WithNodes(p.nodes);
  }
  StatusOr<Eigen::Quaterniond> q = ResolveRotation(p.rotation);
  if (!q.ok()) return std::move(q).status().WithNodes(p.nodes);
  SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));
  const Eigen::Matrix3d rot = q->toRotationMatrix();

  Vec3 pivot = Vec3::Zero();
  if (p.pivot) {
    pivot = *p.pivot;
  } else {
    for (NodeId id : p.nodes) pivot += s.Get(id).position;
    pivot /= static_cast<double>(p.nodes.size());
  }

  EditBuilder b(s);
  for (NodeId id : p.nodes) {
    Vec3 target = rot * (s.Get(id).position - pivot) + pivot + p.translation;
    if (!target.allFinite())
      return Status::InvalidArgument("node " + ToString(id) +
                                     " would move to a non-finite position")
          .WithReason("NON_FINITE")
          .WithNodes({id});
    b.SetPosition(id, target);
  }
  OpResult out;
  out.edit = b.Finish();
  out.report.summary =
      "transformed " + std::to_string(p.nodes.size()) + (p.nodes.size() == 1 ? " node" : " nodes");
  out.report.nodes = p.nodes;
  out.report.values = {{"pivot_x", pivot.x()}, {"pivot_y", pivot.y()}, {"pivot_z", pivot.z()}};
  return out;
}

}  // namespace skeletonlab::ops
