// remove-spurious: branches whose end balls intersect, among the selected
// branches or all of them.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  std::vector<LinkPair> branches = c.SelectedBranches();
  auto* d = c.Form(
      QStringLiteral("remove-spurious"), QStringLiteral("Remove spurious branches"),
      QStringLiteral(
          "Removes every branch whose two end balls intersect (distance between the ends "
          "< scale x the sum of their radii), shortest first, until none is left."));
  AddBranchScope(d, branches.size());
  d->AddOptionalDouble(QStringLiteral("scale"), QStringLiteral("Scale"), 1.0, 0, 100,
                       QStringLiteral("default (1.0)"), 3);
  AddProtection(d);
  c.Open(d, [&c, d, branches] {
    bool all = AllBranches(d, branches.size());
    v1::Command cmd;
    auto* op = cmd.mutable_remove_spurious();
    if (!all) AddBranches(op, branches);
    if (auto s = d->OptionalDouble(QStringLiteral("scale"))) op->set_scale(*s);
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Remove spurious"), all);
  });
}

const ActionRegistration kRemoveSpurious{{
    .id = "remove-spurious",
    .label = "Remove spurious...",
    .shortcut = "X",
    .tip = "Remove branches whose end balls intersect (selected branches, or all)",
    .order = 30,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
