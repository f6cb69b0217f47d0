// link and unlink: the two selected nodes.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Link(ActionContext& c) {
  if (!c.NeedNodes(2, 2, QStringLiteral("Link"))) return;
  auto n = c.SelectedNodes();
  v1::Command cmd;
  cmd.mutable_link()->set_a(n[0]);
  cmd.mutable_link()->set_b(n[1]);
  c.Send({cmd}, QStringLiteral("Link"));
}

void Unlink(ActionContext& c) {
  if (!c.NeedNodes(2, 2, QStringLiteral("Unlink"))) return;
  auto n = c.SelectedNodes();
  v1::Command cmd;
  cmd.mutable_unlink()->set_a(n[0]);
  cmd.mutable_unlink()->set_b(n[1]);
  c.Send({cmd}, QStringLiteral("Unlink"));
}

const ActionRegistration kLink{{
    .id = "link",
    .label = "Link",
    .shortcut = "L",
    .tip = "Link the two selected nodes",
    .order = 50,
    .toolbar = true,
    .run = Link,
}};
const ActionRegistration kUnlink{{
    .id = "unlink",
    .label = "Unlink",
    .shortcut = "U",
    .tip = "Remove the link between the two selected nodes",
    .order = 60,
    .toolbar = true,
    .run = Unlink,
}};

}  // namespace
}  // namespace skeletonlab::desktop
