#include "skeletonlab/ops/articulation.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> SetArticulation(const Skeleton& s, const ArticulationParams& p) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(p.nodes, "nodes"));
  SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));
  if (p.on) {
    std::vector<NodeId> not_joints;
    for (NodeId id : p.nodes)
      if (s.Degree(id) != 2) not_joints.push_back(id);
    if (!not_joints.empty())
      return Status::FailedPrecondition(
                 "only joints can be articulations; " +
                 std::string(not_joints.size() == 1 ? "node " : "nodes ") + JoinIds(not_joints) +
                 (not_joints.size() == 1 ? " is not a joint" : " are not joints"))
          .WithReason("NOT_A_JOINT")
          .WithNodes(not_joints);
  }
  EditBuilder b(s);
  std::vector<NodeId> changed;
  for (NodeId id : p.nodes) {
    if (s.Get(id).articulation == p.on) continue;
    b.SetArticulation(id, p.on);
    changed.push_back(id);
  }
  OpResult out;
  out.edit = b.Finish();
  out.report.summary = std::string(p.on ? "marked " : "unmarked ") +
                       std::to_string(changed.size()) +
                       (changed.size() == 1 ? " articulation" : " articulations");
  out.report.nodes = changed;
  return out;
}

}  // namespace skeletonlab::ops
