#include "skeletonlab/ops/transform_all.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> TransformAll(const Skeleton& s, const TransformAllParams& p) {
  SKL_ASSIGN_OR_RETURN(Eigen::Quaterniond rotation, ResolveRotation(p.rotation));
  SKL_RETURN_IF_ERROR(RequireFinite(p.translation, "translation"));
  if (p.pivot) SKL_RETURN_IF_ERROR(RequireFinite(*p.pivot, "pivot"));
  if (!std::isfinite(p.scale) || p.scale <= 0)
    return Status::InvalidArgument("scale must be finite and positive, got " +
                                   std::to_string(p.scale))
        .WithReason("BAD_SCALE");
  OpResult out;
  if (s.empty()) {
    out.report.summary = "empty skeleton: nothing to transform";
    out.report.values = {{"moved_nodes", 0.0}};
    return out;
  }
  Vec3 pivot = Vec3::Zero();
  if (p.pivot) {
    pivot = *p.pivot;
  } else {
    // Centroid, accumulated relative to one node to keep precision far from 0.
    std::optional<Vec3> origin;
    Vec3 sum = Vec3::Zero();
    s.ForEachNode([&](const Node& n) {
      if (!origin) origin = n.position;
      sum += n.position - *origin;
    });
    pivot = *origin + sum / double(s.NodeCount());
  }
  const Eigen::Matrix3d m = p.scale * rotation.toRotationMatrix();
  EditBuilder b(s);
  std::vector<NodeId> overflow;
  s.ForEachNode([&](const Node& node) {
    Node n = node;
    n.position = m * (node.position - pivot) + pivot + p.translation;
    n.radius = p.scale * node.radius;
    if (!n.position.allFinite() || !std::isfinite(n.radius)) {
      overflow.push_back(n.id);
      return;
    }
    b.SetNode(n);
  });
  if (!overflow.empty()) {
    std::sort(overflow.begin(), overflow.end());
    if (overflow.size() > 16) overflow.resize(16);
    return Status::InvalidArgument("the transform would move nodes " + JoinIds(overflow) +
                                   " beyond the range of finite values")
        .WithReason("NON_FINITE_RESULT")
        .WithNodes(overflow);
  }
  out.edit = b.Finish();
  out.report.summary = s.NodeCount() == 1 ? std::string("transformed the only node")
                                           : "transformed all " + std::to_string(s.NodeCount()) +
                                                 " nodes";
  out.report.values = {{"moved_nodes", double(out.edit.changed_nodes.size())},
                       {"pivot_x", pivot.x()},
                       {"pivot_y", pivot.y()},
                       {"pivot_z", pivot.z()}};
  return out;
}

}  // namespace skeletonlab::ops
