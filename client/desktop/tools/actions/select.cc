// The Select menu: whole selections, and every node of one kind.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

ActionHandler SelectKind(v1::NodeKind kind) {
  return [kind](ActionContext& c) {
    v1::SetSelectionRequest req;
    req.set_mode(v1::SetSelectionRequest::REPLACE);
    req.set_kind(kind);
    c.commander()->Select(std::move(req));
  };
}

const ActionRegistration kAll{{
    .id = "select.all",
    .label = "Select all",
    .menu = "Select",
    .shortcut = "Ctrl+A",
    .tip = "Select every node (every branch in branch mode)",
    .order = 10,
    .run = [](ActionContext& c) { c.commander()->SelectAll(!c.node_mode()); },
}};
const ActionRegistration kNone{{
    .id = "select.none",
    .label = "Select none",
    .menu = "Select",
    .shortcut = "Esc",
    .tip = "Clear the selection (or leave add-node and pick modes)",
    .order = 20,
    .run = [](ActionContext& c) { c.interaction()->Escape(); },
}};
const ActionRegistration kLeaves{{
    .id = "select.leaves",
    .label = "Select leaves",
    .menu = "Select",
    .tip = "Select every leaf",
    .order = 30,
    .run = SelectKind(v1::NODE_KIND_LEAF),
}};
const ActionRegistration kBranching{{
    .id = "select.branching",
    .label = "Select branching nodes",
    .menu = "Select",
    .tip = "Select every branching node",
    .order = 40,
    .run = SelectKind(v1::NODE_KIND_BRANCHING),
}};
const ActionRegistration kArticulations{{
    .id = "select.articulations",
    .label = "Select articulations",
    .menu = "Select",
    .tip = "Select every articulation",
    .order = 50,
    .run = SelectKind(v1::NODE_KIND_ARTICULATION),
}};

}  // namespace
}  // namespace skeletonlab::desktop
