// The desktop's actions: every operation of the API and the editor's own
// commands, with their menus, shortcuts, tooltips and handlers. Each action
// lives in one file of tools/actions/ with its handler and registers itself
// there, once:
//
//   const ActionRegistration kPrune{{
//       .id = "prune", .label = "Prune", .shortcut = "P", .order = 10, .toolbar = true,
//       .run = Run}};
//
// An id that names an operation of the descriptor (skeletonlab/v1/catalog.h)
// takes from it the menu and the mode (the operation's group: node, branch,
// skeleton-wide), and the tooltip (its summary), unless the action says
// otherwise; a second action of one operation ("paste.rotated") names it in
// `operation`. An operation without an action file of its own still gets a
// generic action, with a dialog made from its message's fields
// (tools/actions/generic.cc). Adding an operation therefore touches at most
// its action file. docs/architecture.md describes the descriptor.
//
// Shortcuts are single keys or one modifier with a key (the paper's users
// disliked cmd+alt+shift combinations). A key may serve node mode and branch
// mode differently (S: slide a joint / resample a branch); only the current
// mode's actions are enabled, so a shortcut is never ambiguous.
#pragma once

#include <QString>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "skeletonlab/v1/catalog.h"

namespace skeletonlab::desktop {

namespace v1 = ::skeletonlab::v1;

class ActionContext;

enum class ActionScope { kAlways, kNodeMode, kBranchMode };

using ActionHandler = std::function<void(ActionContext&)>;
using ActionState = std::function<bool(const ActionContext&)>;

// What an action file registers. Fields left unset follow from the
// operation, when the action has one.
struct ActionDef {
  const char* id = nullptr;         // "remove", "view.front"; an operation's name for its action
  const char* operation = nullptr;  // for a second action of an operation ("paste" for "paste.rotated")
  const char* label = nullptr;      // menu text
  const char* menu = nullptr;       // default: the operation's group ("Node", "Branch", "Skeleton")
  const char* shortcut = "";        // QKeySequence text, "" for none
  const char* tip = nullptr;        // default: the operation's summary
  QString (*tip_text)() = nullptr;  // a tip computed when the catalogue is built
  std::optional<ActionScope> scope = std::nullopt;  // default: the operation's group (always for the others)
  int order = 1000;                  // position in its menu (and on the toolbar)
  bool toolbar = false;              // shown on the toolbar
  bool checkable = false;
  bool needs_document = false;  // disabled without an open document (implied by the menus
                                // Edit, Select, Node, Branch, Skeleton, Review and Document)
  ActionHandler run = nullptr;
  ActionState checked = nullptr;  // a checkable action's state, read whenever the window updates
  // Whether the action may run now (besides its scope and document), read
  // whenever the window updates; unset: always ("Mark reviewed" only in
  // review mode). Two actions with one shortcut must never be enabled
  // together.
  ActionState enabled = nullptr;
};

// Registers an action at load time (a file-scope constant in its file).
struct ActionRegistration {
  explicit ActionRegistration(ActionDef def);
};

// An action as the window builds it.
struct ActionSpec {
  QString id;
  QString label;
  QString menu;
  QString shortcut;
  QString tip;  // one sentence for the tooltip and status bar
  ActionScope scope = ActionScope::kAlways;
  bool toolbar = false;
  bool checkable = false;
  bool needs_document = false;
  const v1::Operation* operation = nullptr;  // the operation it sends, if any
  ActionHandler run;
  ActionState checked;
  ActionState enabled;
};

// The menus, in menu-bar order.
const std::vector<QString>& ActionMenus();
// Every action, in menu order (menus as ActionMenus(), then `order`).
const std::vector<ActionSpec>& ActionCatalog();
// nullptr for an unknown id.
const ActionSpec* FindAction(std::string_view id);
// "Remove (Del): ..." as the tooltip shows it.
QString ActionTooltip(const ActionSpec& spec);
// The spec of an operation without an action file (tools/actions/generic.cc).
ActionSpec GenericAction(const v1::Operation& op);

}  // namespace skeletonlab::desktop
