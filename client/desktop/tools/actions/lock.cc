// lock and unlock: a locked node is kept as it is. Explicit edits that would
// move, resize or remove it are refused (NODE_LOCKED), automatic operations
// leave it alone, and the move and rotate handles do not drag it
// (tools/interaction.cc). The view draws it as a square in a dark frame.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

ActionHandler SetLock(bool on) {
  return [on](ActionContext& c) {
    const QString what = on ? QStringLiteral("Lock") : QStringLiteral("Unlock");
    if (!c.NeedNodes(1, SIZE_MAX, what)) return;
    auto n = c.SelectedNodes();
    const std::size_t already = std::size_t(std::count_if(
        n.begin(), n.end(), [&c, on](std::uint64_t id) { return c.mirror().Locked(id) == on; }));
    if (already == n.size()) {
      c.Info(QStringLiteral("%1: %2 %3 already")
                 .arg(what)
                 .arg(n.size() == 1 ? QStringLiteral("the selected node is")
                                    : QStringLiteral("the %1 selected nodes are").arg(n.size()))
                 .arg(on ? QStringLiteral("locked") : QStringLiteral("unlocked")));
      return;
    }
    v1::Command cmd;
    if (on)
      AddNodes(cmd.mutable_lock(), n);
    else
      AddNodes(cmd.mutable_unlock(), n);
    c.Send({cmd}, what);
  };
}

const ActionRegistration kLock{{
    .id = "lock",
    .label = "Lock",
    .shortcut = "Shift+L",
    .tip = "Lock the selected nodes: edits will not move, resize or remove them",
    .order = 230,
    .run = SetLock(true),
}};
const ActionRegistration kUnlock{{
    .id = "unlock",
    .label = "Unlock",
    .shortcut = "Alt+L",
    .tip = "Unlock the selected nodes",
    .order = 240,
    .run = SetLock(false),
}};

}  // namespace
}  // namespace skeletonlab::desktop
