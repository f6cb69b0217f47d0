// transform: rotate the selected nodes about a pivot, then translate (the
// rotate handle streams its rotations through tools/drag_stream.cc).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Transform"))) return;
  auto n = c.SelectedNodes();
  auto* d = c.Form(QStringLiteral("transform"), QStringLiteral("Transform %1").arg(Counted(n.size(), "node", "nodes")),
                   QStringLiteral("Rotate about the pivot, then translate."));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 1, 0));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 0, -3600, 3600, 3);
  d->AddVector(QStringLiteral("pivot"), QStringLiteral("Pivot (default: centroid)"), c.Centroid(n));
  d->AddVector(QStringLiteral("translation"), QStringLiteral("Translation"), QVector3D());
  c.Open(d, [&c, d, n] {
    v1::Command cmd;
    auto* op = cmd.mutable_transform();
    AddNodes(op, n);
    *op->mutable_rotation() =
        AxisAngle(d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")));
    *op->mutable_pivot() = Vec(d->Vector(QStringLiteral("pivot")));
    *op->mutable_translation() = Vec(d->Vector(QStringLiteral("translation")));
    c.Send({cmd}, QStringLiteral("Transform"));
  });
}

const ActionRegistration kTransform{{
    .id = "transform",
    .label = "Transform...",
    .shortcut = "T",
    .tip = "Rotate (and translate) the selected nodes about a pivot",
    .order = 130,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
