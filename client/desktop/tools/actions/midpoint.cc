// midpoint: a node halfway between the two selected (linked) nodes.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedNodes(2, 2, QStringLiteral("Midpoint"))) return;
  auto n = c.SelectedNodes();
  v1::Command cmd;
  cmd.mutable_midpoint()->set_a(n[0]);
  cmd.mutable_midpoint()->set_b(n[1]);
  c.Send({cmd}, QStringLiteral("Midpoint"));
}

const ActionRegistration kMidpoint{{
    .id = "midpoint",
    .label = "Midpoint",
    .shortcut = "I",
    .tip = "Insert a node halfway between two selected linked nodes",
    .order = 30,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
