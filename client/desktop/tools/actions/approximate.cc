// approximate: keeps a subset of the selected branches' nodes (or every
// branch's), by Douglas-Peucker or by radius distance.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  std::vector<LinkPair> branches = c.SelectedBranches();
  auto* d = c.Form(QStringLiteral("approximate"), QStringLiteral("Approximate"),
                   QStringLiteral("Keeps a subset of each branch's original nodes; ends and "
                                  "articulations always stay."));
  AddBranchScope(d, branches.size());
  d->AddEnum(QStringLiteral("method"), QStringLiteral("Method"),
             v1::ApproximateOp::Method_descriptor(),
             {{v1::ApproximateOp::DOUGLAS_PEUCKER, QStringLiteral("Douglas-Peucker (tolerance)")},
              {v1::ApproximateOp::RADIUS_DISTANCE,
               QStringLiteral("Radius distance (scale x sum of radii)")}});
  d->AddOptionalDouble(QStringLiteral("tolerance"), QStringLiteral("Tolerance (model units)"),
                       c.mirror().MeanRadius() * 0.5, 0, 1e9,
                       QStringLiteral("default (relative to the radii)"), 5);
  d->AddOptionalDouble(QStringLiteral("scale"), QStringLiteral("Scale"), 1.0, 0, 100,
                       QStringLiteral("default"), 3);
  AddProtection(d);
  c.Open(d, [&c, d, branches] {
    bool all = AllBranches(d, branches.size());
    v1::Command cmd;
    auto* op = cmd.mutable_approximate();
    if (!all) AddBranches(op, branches);
    op->set_all(all);
    op->set_method(v1::ApproximateOp::Method(d->EnumValue(QStringLiteral("method"))));
    // Only the chosen method's parameter is sent.
    if (op->method() == v1::ApproximateOp::RADIUS_DISTANCE) {
      if (auto s = d->OptionalDouble(QStringLiteral("scale"))) op->set_scale(*s);
    } else if (auto t = d->OptionalDouble(QStringLiteral("tolerance"))) {
      op->set_tolerance(*t);
    }
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Approximate"), all);
  });
}

const ActionRegistration kApproximate{{
    .id = "approximate",
    .label = "Approximate...",
    .shortcut = "D",
    .tip = "Keep a subset of each selected branch's nodes (Douglas-Peucker or radius distance)",
    .order = 50,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
