// smooth: Laplacian smoothing of the selected branches (or every branch).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  std::vector<LinkPair> branches = c.SelectedBranches();
  auto* d = c.Form(QStringLiteral("smooth"), QStringLiteral("Smooth"),
                   QStringLiteral("Laplacian smoothing of the joints; ends and articulations stay "
                                  "fixed."));
  AddBranchScope(d, branches.size());
  d->AddOptionalInt(QStringLiteral("iterations"), QStringLiteral("Iterations"), 3, 1, 10000,
                    QStringLiteral("default"));
  d->AddOptionalDouble(QStringLiteral("strength"), QStringLiteral("Strength (0..1)"), 0.5, 0, 1,
                       QStringLiteral("default"), 3);
  d->AddBool(QStringLiteral("radii"), QStringLiteral("Smooth the radii too"), false);
  AddProtection(d);
  c.Open(d, [&c, d, branches] {
    bool all = AllBranches(d, branches.size());
    v1::Command cmd;
    auto* op = cmd.mutable_smooth();
    if (!all) AddBranches(op, branches);
    if (auto it = d->OptionalInt(QStringLiteral("iterations"))) op->set_iterations(std::uint32_t(*it));
    if (auto s = d->OptionalDouble(QStringLiteral("strength"))) op->set_strength(*s);
    op->set_radii(d->Bool(QStringLiteral("radii")));
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Smooth"), all);
  });
}

const ActionRegistration kSmooth{{
    .id = "smooth",
    .label = "Smooth...",
    .shortcut = "Shift+S",
    .tip = "Laplacian smoothing of the selected branches' joints",
    .order = 60,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
