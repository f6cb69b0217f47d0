// resample: a node count, a spacing or a percentage for the selected branches
// (or all).
#include <cmath>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  std::vector<LinkPair> branches = c.SelectedBranches();
  std::size_t current = 0;
  if (branches.size() == 1)
    if (auto p = c.mirror().Branch(branches[0])) current = p->nodes.size();
  auto* d = c.Form(
      QStringLiteral("resample"), QStringLiteral("Resample"),
      QStringLiteral("Arc-length resampling of positions and radii. Ends and articulations keep "
                     "their place; the count cannot go below them.%1")
          .arg(current ? QStringLiteral(" The branch has %1 nodes now.").arg(current) : QString()));
  AddBranchScope(d, branches.size());
  // The choices follow the `target` oneof: count, spacing, percentage.
  d->AddChoice(QStringLiteral("target"), QStringLiteral("Target"),
               {QStringLiteral("node count per branch"), QStringLiteral("spacing (model units)"),
                QStringLiteral("percentage of the current count")});
  d->AddDouble(QStringLiteral("value"), QStringLiteral("Value"),
               current ? std::max<double>(2, current / 2) : 8, 0, 1e9, 4);
  d->AddBool(QStringLiteral("smooth"),
             QStringLiteral("Smooth curve (Catmull-Rom) instead of the polyline"), false);
  AddProtection(d);
  c.Open(d, [&c, d, branches] {
    bool all = AllBranches(d, branches.size());
    v1::Command cmd;
    auto* op = cmd.mutable_resample();
    if (!all) AddBranches(op, branches);
    op->set_all(all);
    double value = d->Double(QStringLiteral("value"));
    switch (d->Choice(QStringLiteral("target"))) {
      case 0:
        op->set_count(static_cast<std::uint32_t>(std::max(0.0, std::round(value))));
        break;
      case 1:
        op->set_spacing(value);
        break;
      default:
        op->set_percentage(value);
        break;
    }
    op->set_smooth_curve(d->Bool(QStringLiteral("smooth")));
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Resample"), all);
  });
}

const ActionRegistration kResample{{
    .id = "resample",
    .label = "Resample...",
    .shortcut = "S",
    .tip = "Give the selected branches a new number of nodes (arc length)",
    .order = 40,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
