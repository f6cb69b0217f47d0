// The Edit menu's own entries: undo and redo of your steps and of your
// selection (on the server), and review comments. Copy and paste are in
// clipboard.cc.
#include <QInputDialog>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Comment(ActionContext& c) {
  const SelectionSet& sel = c.model()->selection();
  QString on =
      sel.nodes.size() == 1 ? QStringLiteral("node %1").arg(*sel.nodes.begin())
      : (sel.nodes.empty() && sel.branches.size() == 1)
          ? QStringLiteral("branch %1-%2").arg(sel.branches[0].first).arg(sel.branches[0].second)
          : QStringLiteral("the document");
  MainWindow* w = c.window();
  auto* d = new QInputDialog(w);
  d->setObjectName(QStringLiteral("dialog.comment"));
  d->setWindowTitle(QStringLiteral("Comment on %1").arg(on));
  d->setLabelText(QStringLiteral("Comment on %1:").arg(on));
  d->setOption(QInputDialog::UsePlainTextEditForTextInput);
  QObject::connect(d, &QInputDialog::textValueSelected, w, [w](const QString& text) {
    if (!text.trimmed().isEmpty()) w->comments()->AddOnSelection(text.trimmed());
  });
  c.Open(d);
}

const ActionRegistration kUndo{{
    .id = "edit.undo",
    .label = "Undo",
    .menu = "Edit",
    .shortcut = "Ctrl+Z",
    .tip = "Undo your latest step in this document (on the server)",
    .order = 10,
    .toolbar = true,
    .run = [](ActionContext& c) { c.commander()->Undo(); },
}};
const ActionRegistration kRedo{{
    .id = "edit.redo",
    .label = "Redo",
    .menu = "Edit",
    .shortcut = "Ctrl+Y",
    .tip = "Redo the step you undid last",
    .order = 20,
    .toolbar = true,
    .run = [](ActionContext& c) { c.commander()->Redo(); },
}};
const ActionRegistration kUndoSelection{{
    .id = "edit.undo_selection",
    .label = "Undo selection",
    .menu = "Edit",
    .shortcut = "Shift+Z",
    .tip = "Go back to your previous selection",
    .order = 30,
    .run = [](ActionContext& c) { c.commander()->UndoSelection(); },
}};
const ActionRegistration kRedoSelection{{
    .id = "edit.redo_selection",
    .label = "Redo selection",
    .menu = "Edit",
    .shortcut = "Shift+Y",
    .tip = "Redo a selection change you undid",
    .order = 40,
    .run = [](ActionContext& c) { c.commander()->RedoSelection(); },
}};
const ActionRegistration kComment{{
    .id = "comment.add",
    .label = "Add comment...",
    .menu = "Edit",
    .shortcut = "Shift+C",
    .tip = "Leave a review comment on the selected node or branch, or on the document",
    .order = 80,
    .run = Comment,
}};

}  // namespace
}  // namespace skeletonlab::desktop
