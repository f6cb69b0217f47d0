// slide: the selected joint along the segment between its neighbours, with a
// live slider. Every slider move is a `slide` of one DragStream (one merge
// key: the whole slide is one undo step).
#include "client/desktop/tools/actions/action.h"
#include "client/desktop/tools/drag_stream.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, 1, QStringLiteral("Slide"))) return;
  std::uint64_t node = c.SelectedNodes()[0];
  const DocumentMirror& m = c.mirror();
  if (!m.Has(node) || m.Neighbors(node).size() != 2) {
    c.Error(QStringLiteral("Slide needs a joint (a node with exactly two links); node %1 has %2.")
                .arg(node)
                .arg(m.Neighbors(node).size()));
    return;
  }
  if (m.Locked(node)) {
    // Every position of the slider would be refused: say it once instead.
    c.Error(QStringLiteral("Slide: node %1 is locked and cannot be moved. Unlock it first (Node > "
                           "Unlock, Alt+L).")
                .arg(node),
            {node});
    return;
  }
  std::uint64_t lo = std::min(m.Neighbors(node)[0], m.Neighbors(node)[1]);
  std::uint64_t hi = std::max(m.Neighbors(node)[0], m.Neighbors(node)[1]);
  // The joint's current t: its projection on the segment.
  const NodeRecord &a = m.Node(lo), &b = m.Node(hi), &p = m.Node(node);
  QVector3D ab(b.x - a.x, b.y - a.y, b.z - a.z), ap(p.x - a.x, p.y - a.y, p.z - a.z);
  double t = ab.lengthSquared() > 0 ? QVector3D::dotProduct(ab, ap) / ab.lengthSquared() : 0.5;
  t = std::clamp(t, 0.0, 1.0);
  auto* d = new SlideDialog(node, lo, hi, t, c.window());
  // The stream outlives the dialog until its last command is answered.
  auto* stream = new DragStream(c.commander(), c.window());
  stream->BeginSlide(node, t);
  QObject::connect(d, &SlideDialog::slid, stream, &DragStream::SetSlide);
  QObject::connect(d, &QDialog::finished, stream, &DragStream::End);
  QObject::connect(stream, &DragStream::settled, stream, &QObject::deleteLater);
  c.Open(d);
}

const ActionRegistration kSlide{{
    .id = "slide",
    .label = "Slide...",
    .shortcut = "S",
    .tip = "Slide the selected joint along the segment between its neighbours",
    .order = 40,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
