// add-node: a mode of the view rather than a dialog: while it is on, each
// click adds a node linked to the selected one (the gesture and its command
// are in tools/interaction.cc).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

const ActionRegistration kAddNode{{
    .id = "add-node",
    .label = "Add node",
    .shortcut = "A",
    .tip = "Click in the view to add nodes linked to the selected node",
    .order = 10,
    .toolbar = true,
    .checkable = true,
    .run = [](ActionContext& c) { c.interaction()->SetAddingNode(!c.interaction()->adding_node()); },
    .checked = [](const ActionContext& c) { return c.interaction()->adding_node(); },
}};

}  // namespace
}  // namespace skeletonlab::desktop
