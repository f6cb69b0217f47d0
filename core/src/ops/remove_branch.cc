#include "skeletonlab/ops/remove_branch.h"

#include <string>

#include "ops/branch_util.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> RemoveBranch(const Skeleton& s, const RemoveBranchParams& p) {
  SKL_ASSIGN_OR_RETURN(Branch branch, RequireBranch(s, p.branch));
  EditBuilder b(s);
  internal::ProtectedRemoval plan =
      internal::PlanProtectedRemoval(b, branch, p.internal_policy, p.protect);
  if (!plan.blocked.empty()) return internal::ProtectedRefusal(b, plan.blocked, "remove-branch");
  NodeId survivor{};
  SKL_RETURN_IF_ERROR(internal::RemoveBranchInto(b, branch, plan.policy, &survivor));
  OpResult out;
  out.edit = b.Finish();
  if (plan.policy != p.internal_policy) out.report.kept = {survivor};
  const std::size_t removed = out.edit.removed_nodes.size();
  out.report.summary = "removed " + std::string(BranchKindName(branch.kind)) + " branch " +
                       ToString(branch.Reference()) + " (" + std::to_string(removed) +
                       (removed == 1 ? " node)" : " nodes)");
  out.report.branches = {branch.Reference()};
  out.report.nodes = {survivor};
  out.report.values = {{"removed_nodes", double(removed)}};
  return out;
}

}  // namespace skeletonlab::ops
