// transform-all: scale, rotate and translate the whole skeleton (to align it
// with its mesh by hand).
#include <array>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  auto* d = c.Form(QStringLiteral("transform-all"), QStringLiteral("Transform the whole skeleton"),
                   QStringLiteral("Scale and rotate about the pivot, then translate (aligning the "
                                  "skeleton to its mesh)."));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 1, 0));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 0, -3600, 3600, 3);
  d->AddVector(QStringLiteral("translation"), QStringLiteral("Translation"), QVector3D());
  d->AddDouble(QStringLiteral("scale"), QStringLiteral("Uniform scale"), 1, 1e-6, 1e6, 5);
  std::array<double, 3> lo{}, hi{};
  QVector3D centre;
  if (c.mirror().Bounds(&lo, &hi))
    centre = QVector3D((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  d->AddVector(QStringLiteral("pivot"), QStringLiteral("Pivot"), centre);
  c.Open(d, [&c, d] {
    v1::Command cmd;
    auto* op = cmd.mutable_transform_all();
    *op->mutable_rotation() =
        AxisAngle(d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")));
    *op->mutable_translation() = Vec(d->Vector(QStringLiteral("translation")));
    op->set_scale(d->Double(QStringLiteral("scale")));
    *op->mutable_pivot() = Vec(d->Vector(QStringLiteral("pivot")));
    c.Send({cmd}, QStringLiteral("Transform all"), true);
  });
}

const ActionRegistration kTransformAll{{
    .id = "transform-all",
    .label = "Transform all...",
    .shortcut = "Alt+T",
    .tip = "Rotate, scale and translate the whole skeleton (align it to the mesh)",
    .order = 50,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
