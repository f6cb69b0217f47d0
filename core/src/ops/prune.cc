#include "skeletonlab/ops/prune.h"

#include <string>

#include "ops/branch_util.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {

StatusOr<OpResult> Prune(const Skeleton& s, const PruneParams& p) {
  SKL_ASSIGN_OR_RETURN(Branch branch, RequireBranch(s, p.branch));
  const std::string name = ToString(branch.Reference());
  if (branch.kind != BranchKind::kLeafEnding)
    return Status::FailedPrecondition("branch " + name + " is " +
                                      (branch.kind == BranchKind::kInternal ? "an internal"
                                       : branch.kind == BranchKind::kRing   ? "a ring"
                                                                            : "a looping") +
                                      " branch, not a leaf-ending one: it has no leaf to prune")
        .WithReason("NOT_LEAF_ENDING")
        .WithNodes({branch.front(), branch.back()});
  const bool front_leaf = s.Degree(branch.front()) == 1;
  // Oriented from the branching end, or from the smaller id of two leaves: the
  // default leaf is the back in both cases.
  NodeId leaf = branch.back();
  if (p.leaf) {
    bool is_leaf_end = *p.leaf == branch.back() || (front_leaf && *p.leaf == branch.front());
    if (!is_leaf_end)
      return Status::InvalidArgument("node " + ToString(*p.leaf) + " is not a leaf end of branch " +
                                     name)
          .WithReason("NOT_A_LEAF_OF_BRANCH")
          .WithNodes({*p.leaf});
    leaf = *p.leaf;
  }
  const NodeId next = s.Neighbors(leaf)[0];
  EditBuilder b(s);
  if (IsProtected(s.Get(leaf), p.protect)) return internal::ProtectedRefusal(b, {&leaf, 1}, "prune");
  b.RemoveNode(leaf);
  OpResult out;
  out.edit = b.Finish();
  out.report.summary = "pruned leaf " + ToString(leaf) + " of branch " + name;
  out.report.nodes = {next};
  out.report.branches = {branch.Reference()};
  out.report.values = {{"removed_nodes", 1.0}};
  return out;
}

}  // namespace skeletonlab::ops
