// fix-external (mesh): every node outside the mesh moves inside.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  auto* d = c.Form(
      QStringLiteral("fix-external"), QStringLiteral("Fix external nodes"),
      QStringLiteral("Every node outside the mesh moves inside along the closest face's normal, by "
                     "its distance plus epsilon. Needs a closed mesh."));
  d->AddOptionalDouble(QStringLiteral("epsilon"), QStringLiteral("Epsilon (model units)"), 0.001, 0,
                       1e9, QStringLiteral("default (0.001 x bounding-box diagonal)"), 6);
  AddProtection(d);
  c.Open(d, [&c, d] {
    v1::Command cmd;
    auto* op = cmd.mutable_fix_external();
    if (auto e = d->OptionalDouble(QStringLiteral("epsilon"))) op->set_epsilon(*e);
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Fix external"), true);
  });
}

const ActionRegistration kFixExternal{{
    .id = "fix-external",
    .label = "Fix external nodes...",
    .shortcut = "Alt+F",
    .tip = "Move every node outside the mesh inside it",
    .order = 10,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
