#include "skeletonlab/ops/pose.h"

#include <algorithm>
#include <string>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Pose(const Skeleton& s, const PoseParams& p) {
  const NodeId id = p.node;
  SKL_RETURN_IF_ERROR(RequireNodes(s, std::span<const NodeId>(&id, 1)));
  const Node& chosen = s.Get(id);
  const std::size_t degree = s.Degree(id);
  if (!(degree == 1 || (degree == 2 && chosen.articulation)))
    return Status::FailedPrecondition("node " + ToString(id) + " is " +
                                      (degree == 2   ? "a joint without the articulation flag"
                                       : degree == 0 ? "an isolated node"
                                                     : "a branching node") +
                                      ": pose needs an articulation or a leaf")
        .WithReason("NOT_ARTICULATION_OR_LEAF")
        .WithNodes({id});
  SKL_ASSIGN_OR_RETURN(Eigen::Quaterniond rotation, ResolveRotation(p.rotation));
  SKL_ASSIGN_OR_RETURN(Branch branch, BranchOf(s, id, s.Neighbors(id)[0]));
  if (branch.kind != BranchKind::kLeafEnding)
    return Status::FailedPrecondition("articulation " + ToString(id) + " lies on " +
                                      std::string(BranchKindName(branch.kind)) + " branch " +
                                      ToString(branch.Reference()) + ", which has no leaf to pose")
        .WithReason("NOT_LEAF_ENDING")
        .WithNodes({branch.front(), branch.back()});
  std::vector<NodeId>& nodes = branch.nodes;
  const bool two_leaves = s.Degree(nodes.front()) == 1 && s.Degree(nodes.back()) == 1;
  if (two_leaves) {
    if (degree != 1)
      return Status::FailedPrecondition(
                 "articulation " + ToString(id) + " lies on a chain between two leaves (" +
                 ToString(nodes.front()) + " and " + ToString(nodes.back()) +
                 "): no side is the fixed one; pose one of the leaves instead")
          .WithReason("NO_BRANCHING_END")
          .WithNodes({nodes.front(), nodes.back()});
    if (nodes.front() == id) std::reverse(nodes.begin(), nodes.end());
  }
  // nodes[0] is the fixed end; find the chosen node and the pivot before it.
  std::size_t i = std::find(nodes.begin(), nodes.end(), id) - nodes.begin();
  SKL_CHECK(i < nodes.size() && i > 0);
  std::size_t l = 0;
  for (std::size_t j = i - 1; j > 0; --j)
    if (s.Get(nodes[j]).articulation) {
      l = j;
      break;
    }
  const Vec3 pivot = s.Get(nodes[l]).position;
  const Eigen::Matrix3d r = rotation.toRotationMatrix();
  EditBuilder b(s);
  std::vector<NodeId> overflow;
  for (std::size_t j = l + 1; j < nodes.size(); ++j) {
    Node n = s.Get(nodes[j]);
    n.position = r * (n.position - pivot) + pivot;
    if (!n.position.allFinite()) overflow.push_back(n.id);
    b.SetNode(n);
  }
  if (!overflow.empty())
    return Status::InvalidArgument("the rotation would move nodes " + JoinIds(overflow) +
                                   " beyond the range of finite coordinates")
        .WithReason("NON_FINITE_RESULT")
        .WithNodes(overflow);
  OpResult out;
  out.edit = b.Finish();
  const std::size_t moved = nodes.size() - l - 1;
  out.report.summary = "posed " + std::to_string(moved) + (moved == 1 ? " node" : " nodes") +
                       " of branch " + ToString(branch.Reference()) + " about node " +
                       ToString(nodes[l]);
  out.report.nodes = {nodes[l]};
  out.report.branches = {branch.Reference()};
  out.report.values = {{"moved_nodes", double(moved)},
                       {"pivot_x", pivot.x()},
                       {"pivot_y", pivot.y()},
                       {"pivot_z", pivot.z()}};
  return out;
}

}  // namespace skeletonlab::ops
