// move: the selected nodes by an exact amount (the move handle streams moves
// through tools/drag_stream.cc).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Move"))) return;
  auto n = c.SelectedNodes();
  auto* d = c.Form(QStringLiteral("move"), QStringLiteral("Move %1").arg(Counted(n.size(), "node", "nodes")),
                   QStringLiteral("Translate by an exact amount, in model units."));
  d->AddVector(QStringLiteral("translation"), QStringLiteral("Translation (x, y, z)"), QVector3D());
  d->AddBool(QStringLiteral("keep_inside"),
             QStringLiteral("Keep inside the mesh (refused if a node would leave it)"), false);
  c.Open(d, [&c, d, n] {
    v1::Command cmd;
    auto* op = cmd.mutable_move();
    AddNodes(op, n);
    *op->mutable_translation() = Vec(d->Vector(QStringLiteral("translation")));
    op->set_keep_inside(d->Bool(QStringLiteral("keep_inside")));
    c.Send({cmd}, QStringLiteral("Move"));
  });
}

const ActionRegistration kMove{{
    .id = "move",
    .label = "Move by...",
    .shortcut = "G",
    .tip = "Translate the selected nodes by an exact amount",
    .order = 120,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
