// prune: the leaf of each selected leaf-ending branch.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedBranches(QStringLiteral("Prune"))) return;
  std::vector<v1::Command> cmds;
  for (const LinkPair& b : c.SelectedBranches()) {
    v1::Command cmd;
    *cmd.mutable_prune()->mutable_branch() = ToLink(b);
    cmds.push_back(std::move(cmd));
  }
  c.Send(std::move(cmds), QStringLiteral("Prune"));
}

const ActionRegistration kPrune{{
    .id = "prune",
    .label = "Prune",
    .shortcut = "P",
    .tip = "Remove the leaf of each selected leaf-ending branch",
    .order = 10,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
