// The Help menu: the table of shortcuts and gestures (view/dialogs.h).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

const ActionRegistration kShortcuts{{
    .id = "help.shortcuts",
    .label = "Shortcuts",
    .menu = "Help",
    .shortcut = "F1",
    .tip = "The table of shortcuts and mouse gestures",
    .order = 10,
    .run =
        [](ActionContext& c) {
          auto* d = new ShortcutsDialog(c.window());
          d->setAttribute(Qt::WA_DeleteOnClose);
          d->show();
        },
}};

}  // namespace
}  // namespace skeletonlab::desktop
