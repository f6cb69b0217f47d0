// set-radius: set, scale or add to the selected nodes' radii (a dialog), and
// the grow and shrink keys (scale by 1.1 and 1/1.1).
#include <QComboBox>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

v1::Command SetRadius(const std::vector<std::uint64_t>& nodes, v1::SetRadiusOp::Mode mode,
                      double value) {
  v1::Command c;
  auto* op = c.mutable_set_radius();
  AddNodes(op, nodes);
  op->set_mode(mode);
  op->set_value(value);
  return c;
}

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Set radius"))) return;
  auto n = c.SelectedNodes();
  double mean = 0;
  for (std::uint64_t id : n) mean += c.mirror().Has(id) ? c.mirror().Node(id).radius : 0;
  mean /= double(n.size());
  auto* d = c.Form(QStringLiteral("set-radius"),
                   QStringLiteral("Set radius of %1").arg(Counted(n.size(), "node", "nodes")),
                   QStringLiteral("The result must be finite and not negative."));
  d->AddEnum(QStringLiteral("mode"), QStringLiteral("Mode"), v1::SetRadiusOp::Mode_descriptor(),
             {{v1::SetRadiusOp::SET, QStringLiteral("Set to")},
              {v1::SetRadiusOp::SCALE, QStringLiteral("Scale by")},
              {v1::SetRadiusOp::ADD, QStringLiteral("Add")}},
             v1::SetRadiusOp::SET);
  d->AddDouble(QStringLiteral("value"), QStringLiteral("Value"), mean, -1e9, 1e9, 5);
  // Each mode starts from its neutral value (the mean radius when setting).
  QObject::connect(d->ChoiceBox(QStringLiteral("mode")),
                   qOverload<int>(&QComboBox::currentIndexChanged), d, [d, mean] {
                     int mode = d->EnumValue(QStringLiteral("mode"));
                     d->SetDouble(QStringLiteral("value"), mode == v1::SetRadiusOp::SCALE ? 1.0
                                                           : mode == v1::SetRadiusOp::ADD ? 0.0
                                                                                          : mean);
                   });
  c.Open(d, [&c, d, n] {
    c.Send({SetRadius(n, v1::SetRadiusOp::Mode(d->EnumValue(QStringLiteral("mode"))),
                      d->Double(QStringLiteral("value")))},
           QStringLiteral("Set radius"));
  });
}

ActionHandler Scale(double factor) {
  return [factor](ActionContext& c) {
    if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Radius"))) return;
    c.Send({SetRadius(c.SelectedNodes(), v1::SetRadiusOp::SCALE, factor)},
           factor > 1 ? QStringLiteral("Grow radius") : QStringLiteral("Shrink radius"));
  };
}

const ActionRegistration kSetRadius{{
    .id = "set-radius",
    .label = "Set radius...",
    .shortcut = "R",
    .tip = "Set, scale or add to the radius of the selected nodes",
    .order = 90,
    .toolbar = true,
    .run = Run,
}};
const ActionRegistration kGrow{{
    .id = "radius.grow",
    .operation = "set-radius",
    .label = "Grow radius",
    .shortcut = "]",
    .tip = "Scale the selected nodes' radii by 1.1",
    .order = 100,
    .run = Scale(1.1),
}};
const ActionRegistration kShrink{{
    .id = "radius.shrink",
    .operation = "set-radius",
    .label = "Shrink radius",
    .shortcut = "[",
    .tip = "Scale the selected nodes' radii by 1/1.1",
    .order = 110,
    .run = Scale(1 / 1.1),
}};

}  // namespace
}  // namespace skeletonlab::desktop
