// copy and paste (Edit menu, node mode): the selected connected nodes to your
// clipboard with a source node; the clipboard onto the selected node, also
// rotated about it.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

v1::Command Copy(const std::vector<std::uint64_t>& nodes, std::uint64_t source) {
  v1::Command c;
  AddNodes(c.mutable_copy(), nodes);
  c.mutable_copy()->set_source(source);
  return c;
}

void RunCopy(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Copy"))) return;
  auto n = c.SelectedNodes();
  if (n.size() == 1) {
    c.Send({Copy(n, n[0])}, QStringLiteral("Copy"));
    return;
  }
  auto* d = c.Form(
      QStringLiteral("copy"), QStringLiteral("Copy %1 nodes").arg(n.size()),
      QStringLiteral("Choose the source: the copied node that will land on (and merge into) the "
                     "destination node when you paste."));
  QStringList ids;
  for (std::size_t i = 0; i < std::min<std::size_t>(n.size(), 2000); ++i)
    ids << QString::number(n[i]);
  // A leaf of the copied piece is the usual choice.
  int preferred = 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(n.size(), 2000); ++i)
    if (c.mirror().Kind(n[i]) == NodeKind::kLeaf) {
      preferred = int(i);
      break;
    }
  d->AddChoice(QStringLiteral("source"), QStringLiteral("Source node"), ids, preferred);
  c.Open(d, [&c, d, n] {
    c.Send({Copy(n, n[std::size_t(d->Choice(QStringLiteral("source")))])}, QStringLiteral("Copy"));
  });
}

ActionHandler RunPaste(bool rotated) {
  return [rotated](ActionContext& c) {
    if (!c.NeedNodes(1, 1, QStringLiteral("Paste (onto the destination node)"))) return;
    std::uint64_t dest = c.SelectedNodes()[0];
    v1::Command cmd;
    cmd.mutable_paste()->set_destination(dest);
    if (!rotated) {
      c.Send({cmd}, QStringLiteral("Paste"));
      return;
    }
    auto* d = c.Form(QStringLiteral("paste"), QStringLiteral("Paste onto node %1").arg(dest),
                     QStringLiteral("Rotate the pasted copy about the destination."));
    d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 0, 1));
    d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 90, -3600, 3600, 3);
    c.Open(d, [&c, d, cmd]() mutable {
      *cmd.mutable_paste()->mutable_rotation() =
          AxisAngle(d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")));
      c.Send({cmd}, QStringLiteral("Paste"));
    });
  };
}

const ActionRegistration kCopy{{
    .id = "copy",
    .label = "Copy",
    .menu = "Edit",
    .shortcut = "Ctrl+C",
    .tip = "Copy the selected (connected) nodes to your clipboard, with a source node",
    .order = 50,
    .run = RunCopy,
}};
const ActionRegistration kPaste{{
    .id = "paste",
    .label = "Paste",
    .menu = "Edit",
    .shortcut = "Ctrl+V",
    .tip = "Paste your clipboard onto the selected node (the copy's source lands on it)",
    .order = 60,
    .run = RunPaste(false),
}};
const ActionRegistration kPasteRotated{{
    .id = "paste.rotated",
    .operation = "paste",
    .label = "Paste rotated...",
    .menu = "Edit",
    .shortcut = "Alt+V",
    .tip = "Paste with a rotation about the destination",
    .order = 70,
    .run = RunPaste(true),
}};

}  // namespace
}  // namespace skeletonlab::desktop
