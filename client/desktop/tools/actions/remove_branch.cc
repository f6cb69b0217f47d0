// remove-branch: the selected branches. When one is internal (two branching
// ends), a dialog asks where its two ends merge, and what is protected;
// otherwise the server's default protection applies.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

std::vector<v1::Command> RemoveBranches(const std::vector<LinkPair>& branches,
                                        v1::RemoveBranchOp::InternalPolicy policy,
                                        const std::optional<v1::TypeSet>& protect = {}) {
  std::vector<v1::Command> cmds;
  for (const LinkPair& b : branches) {
    v1::Command cmd;
    *cmd.mutable_remove_branch()->mutable_branch() = ToLink(b);
    cmd.mutable_remove_branch()->set_policy(policy);
    if (protect) *cmd.mutable_remove_branch()->mutable_protect_types() = *protect;
    cmds.push_back(std::move(cmd));
  }
  return cmds;
}

void Run(ActionContext& c) {
  if (!c.NeedBranches(QStringLiteral("Remove branch"))) return;
  std::vector<LinkPair> branches = c.SelectedBranches();
  const DocumentMirror& m = c.mirror();
  // Internal branches (two distinct branching ends) ask where the ends merge.
  std::optional<std::pair<std::uint64_t, std::uint64_t>> internal;
  for (const LinkPair& b : branches) {
    auto path = m.Branch(b);
    if (!path || path->ring || path->looping || path->nodes.size() < 2) continue;
    std::uint64_t s = path->nodes.front(), e = path->nodes.back();
    if (m.Neighbors(s).size() >= 3 && m.Neighbors(e).size() >= 3)
      internal = std::make_pair(std::min(s, e), std::max(s, e));
  }
  if (!internal) {
    c.Send(RemoveBranches(branches, v1::RemoveBranchOp::MERGE_MIDPOINT),
           QStringLiteral("Remove branch"));
    return;
  }
  auto* d = c.Form(
      QStringLiteral("remove-branch"), QStringLiteral("Remove internal branch"),
      QStringLiteral("An internal branch joins two branching nodes (here %1 and %2). Removing it "
                     "merges them into one node, which keeps the links of both. Where should it "
                     "be?")
          .arg(internal->first)
          .arg(internal->second));
  d->AddEnum(QStringLiteral("policy"), QStringLiteral("Merged node"),
             v1::RemoveBranchOp::InternalPolicy_descriptor(),
             {{v1::RemoveBranchOp::MERGE_MIDPOINT, QStringLiteral("at the midpoint of the two ends")},
              {v1::RemoveBranchOp::KEEP_START,
               QStringLiteral("at node %1 (the start: smaller id)").arg(internal->first)},
              {v1::RemoveBranchOp::KEEP_END,
               QStringLiteral("at node %1 (the end)").arg(internal->second)}});
  AddProtection(d);
  c.Open(d, [&c, d, branches] {
    auto policy = v1::RemoveBranchOp::InternalPolicy(d->EnumValue(QStringLiteral("policy")));
    c.Send(RemoveBranches(branches, policy, Protection(d)), QStringLiteral("Remove branch"));
  });
}

const ActionRegistration kRemoveBranch{{
    .id = "remove-branch",
    .label = "Remove branch",
    .shortcut = "Del",
    .tip = "Remove the selected branches (internal ones ask where their ends merge)",
    .order = 20,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
