// The Document menu: its members (the owner shares it, view/dialogs.h
// MembersDialog).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Members(ActionContext& c) {
  MainWindow* w = c.window();
  auto* d = new MembersDialog(c.session(), c.model()->document(), w);
  QObject::connect(d, &MembersDialog::error, w, [w](const QString& text) { w->ShowError(text); });
  c.Open(d);
}

const ActionRegistration kMembers{{
    .id = "document.members",
    .label = "Members...",
    .menu = "Document",
    .tip = "Who may see the document and their roles; the owner adds, changes and removes "
           "members",
    .order = 10,
    .run = Members,
}};

}  // namespace
}  // namespace skeletonlab::desktop
