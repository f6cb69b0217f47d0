#include "skeletonlab/ops/move.h"

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Move(const Skeleton& s, const MoveParams& p, const SurfaceQuery* surface) {
  SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(p.nodes, "nodes to move"));
  if (Status st = RequireFinite(p.translation, "translation"); !st.ok())
    return std::move(st).WithNodes(p.nodes);
  SKL_RETURN_IF_ERROR(RequireNodes(s, p.nodes));
  if (p.keep_inside) {
    if (surface == nullptr)
      return Status::FailedPrecondition("keep inside needs a mesh, and the document has none")
          .WithReason("NO_MESH")
          .WithNodes(p.nodes);
    if (!surface->IsClosed())
      return Status::FailedPrecondition(
                 "keep inside needs a closed mesh, and the document's mesh is not closed")
          .WithReason("MESH_NOT_CLOSED")
          .WithNodes(p.nodes);
  }

  EditBuilder b(s);
  std::vector<NodeId> outside;
  for (NodeId id : p.nodes) {
    Vec3 target = s.Get(id).position + p.translation;
    if (!target.allFinite())
      return Status::InvalidArgument("node " + ToString(id) +
                                     " would move to a non-finite position")
          .WithReason("NON_FINITE")
          .WithNodes({id});
    if (p.keep_inside && !surface->IsInside(target)) outside.push_back(id);
    b.SetPosition(id, target);
  }
  if (!outside.empty())
    return Status::FailedPrecondition("the move would take " +
                                      std::string(outside.size() == 1 ? "node " : "nodes ") +
                                      JoinIds(outside) + " outside the mesh")
        .WithReason("WOULD_LEAVE_MESH")
        .WithNodes(outside);

  OpResult out;
  out.edit = b.Finish();
  out.report.summary =
      "moved " + std::to_string(p.nodes.size()) + (p.nodes.size() == 1 ? " node" : " nodes");
  out.report.nodes = p.nodes;
  return out;
}

}  // namespace skeletonlab::ops
