// The action catalogue (tools/operations.h) without a window: every action
// keeps its id, label, menu, place, shortcut, mode and toolbar entry (the
// annotations' among them: set type, tag, untag, lock, unlock, select by type
// or tag, colour by type), the view's framing (frame selection, zoom in
// and out) and mesh outline, and the review menu and the members dialog; every operation of the
// descriptor has its action, with the descriptor's group and summary; the formats in the import
// tooltip are the descriptor's; no two actions enabled together share a shortcut.
#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QKeySequence>
#include <set>

#include "client/desktop/tools/command_parts.h"
#include "client/desktop/tools/operations.h"
#include "skeletonlab/v1/catalog.h"

namespace skeletonlab::desktop {
namespace {

struct Expected {
  const char* id;
  const char* label;
  const char* menu;
  const char* shortcut;
  ActionScope scope;
  bool toolbar;
  bool checkable;
};

// The menus as the tests and the users know them, in menu order.
const Expected kExpected[] = {
    {"file.connect", "Connect to server...", "File", "", ActionScope::kAlways, false, false},
    {"file.open", "Open document...", "File", "Ctrl+O", ActionScope::kAlways, true, false},
    {"file.import", "Import skeleton...", "File", "Ctrl+I", ActionScope::kAlways, true, false},
    {"file.export", "Export...", "File", "Ctrl+E", ActionScope::kAlways, false, false},
    {"file.attach_mesh", "Attach mesh...", "File", "Ctrl+U", ActionScope::kAlways, false, false},
    {"file.extract", "New from mesh (extract)...", "File", "Ctrl+N", ActionScope::kAlways, false,
     false},
    {"file.picture", "Save picture...", "File", "Ctrl+P", ActionScope::kAlways, false, false},
    {"file.quit", "Quit", "File", "Ctrl+Q", ActionScope::kAlways, false, false},
    {"edit.undo", "Undo", "Edit", "Ctrl+Z", ActionScope::kAlways, true, false},
    {"edit.redo", "Redo", "Edit", "Ctrl+Y", ActionScope::kAlways, true, false},
    {"edit.undo_selection", "Undo selection", "Edit", "Shift+Z", ActionScope::kAlways, false,
     false},
    {"edit.redo_selection", "Redo selection", "Edit", "Shift+Y", ActionScope::kAlways, false,
     false},
    {"copy", "Copy", "Edit", "Ctrl+C", ActionScope::kNodeMode, false, false},
    {"paste", "Paste", "Edit", "Ctrl+V", ActionScope::kNodeMode, false, false},
    {"paste.rotated", "Paste rotated...", "Edit", "Alt+V", ActionScope::kNodeMode, false, false},
    {"comment.add", "Add comment...", "Edit", "Shift+C", ActionScope::kAlways, false, false},
    {"select.all", "Select all", "Select", "Ctrl+A", ActionScope::kAlways, false, false},
    {"select.none", "Select none", "Select", "Esc", ActionScope::kAlways, false, false},
    {"select.leaves", "Select leaves", "Select", "", ActionScope::kAlways, false, false},
    {"select.branching", "Select branching nodes", "Select", "", ActionScope::kAlways, false,
     false},
    {"select.articulations", "Select articulations", "Select", "", ActionScope::kAlways, false,
     false},
    {"select.type", "Select by type...", "Select", "Alt+Y", ActionScope::kAlways, false, false},
    {"select.tag", "Select by tag...", "Select", "Alt+K", ActionScope::kAlways, false, false},
    {"mode.node", "Node mode", "View", "N", ActionScope::kAlways, true, true},
    {"mode.branch", "Branch mode", "View", "B", ActionScope::kAlways, true, true},
    {"mode.toggle", "Switch mode", "View", "Tab", ActionScope::kAlways, false, false},
    {"handle.none", "Select tool", "View", "Q", ActionScope::kAlways, true, true},
    {"handle.move", "Move handle", "View", "W", ActionScope::kAlways, true, true},
    {"handle.rotate", "Rotate handle", "View", "E", ActionScope::kAlways, true, true},
    {"view.front", "Front view", "View", "1", ActionScope::kAlways, true, false},
    {"view.side", "Side view", "View", "2", ActionScope::kAlways, true, false},
    {"view.top", "Top view", "View", "3", ActionScope::kAlways, true, false},
    {"view.fit", "Fit", "View", "F", ActionScope::kAlways, true, false},
    {"view.frame_selection", "Frame selection", "View", "Shift+F", ActionScope::kAlways, true,
     false},
    {"view.zoom_in", "Zoom in", "View", "+", ActionScope::kAlways, false, false},
    {"view.zoom_out", "Zoom out", "View", "-", ActionScope::kAlways, false, false},
    {"view.balls", "Show balls", "View", "O", ActionScope::kAlways, true, true},
    {"view.color_by_type", "Colour by type", "View", "V", ActionScope::kAlways, true, true},
    {"view.mesh", "Show mesh", "View", "H", ActionScope::kAlways, true, true},
    {"view.wireframe", "Mesh as wireframe", "View", "Shift+H", ActionScope::kAlways, false, true},
    {"view.mesh_outline", "Mesh outline", "View", "Alt+H", ActionScope::kAlways, false, true},
    {"add-node", "Add node", "Node", "A", ActionScope::kNodeMode, true, true},
    {"remove", "Remove", "Node", "Del", ActionScope::kNodeMode, true, false},
    {"midpoint", "Midpoint", "Node", "I", ActionScope::kNodeMode, true, false},
    {"slide", "Slide...", "Node", "S", ActionScope::kNodeMode, true, false},
    {"link", "Link", "Node", "L", ActionScope::kNodeMode, true, false},
    {"unlink", "Unlink", "Node", "U", ActionScope::kNodeMode, true, false},
    {"merge", "Merge...", "Node", "M", ActionScope::kNodeMode, true, false},
    {"articulation", "Articulation", "Node", "J", ActionScope::kNodeMode, true, false},
    {"set-radius", "Set radius...", "Node", "R", ActionScope::kNodeMode, true, false},
    {"radius.grow", "Grow radius", "Node", "]", ActionScope::kNodeMode, false, false},
    {"radius.shrink", "Shrink radius", "Node", "[", ActionScope::kNodeMode, false, false},
    {"move", "Move by...", "Node", "G", ActionScope::kNodeMode, false, false},
    {"transform", "Transform...", "Node", "T", ActionScope::kNodeMode, false, false},
    {"set-type", "Set type...", "Node", "Y", ActionScope::kNodeMode, false, false},
    {"tag", "Tag...", "Node", "K", ActionScope::kNodeMode, false, false},
    {"untag", "Untag...", "Node", "Shift+K", ActionScope::kNodeMode, false, false},
    {"lock", "Lock", "Node", "Shift+L", ActionScope::kNodeMode, false, false},
    {"unlock", "Unlock", "Node", "Alt+L", ActionScope::kNodeMode, false, false},
    {"prune", "Prune", "Branch", "P", ActionScope::kBranchMode, true, false},
    {"remove-branch", "Remove branch", "Branch", "Del", ActionScope::kBranchMode, true, false},
    {"remove-spurious", "Remove spurious...", "Branch", "X", ActionScope::kBranchMode, true, false},
    {"resample", "Resample...", "Branch", "S", ActionScope::kBranchMode, true, false},
    {"approximate", "Approximate...", "Branch", "D", ActionScope::kBranchMode, true, false},
    {"smooth", "Smooth...", "Branch", "Shift+S", ActionScope::kBranchMode, true, false},
    {"cleanup-clusters", "Clean up clusters...", "Branch", "C", ActionScope::kBranchMode, false,
     false},
    {"fix-external", "Fix external nodes...", "Skeleton", "Alt+F", ActionScope::kAlways, true,
     false},
    {"recenter", "Recenter...", "Skeleton", "Alt+R", ActionScope::kAlways, true, false},
    {"estimate-radii", "Estimate radii", "Skeleton", "Alt+E", ActionScope::kAlways, false, false},
    {"pose", "Pose...", "Skeleton", "Alt+P", ActionScope::kNodeMode, false, false},
    {"transform-all", "Transform all...", "Skeleton", "Alt+T", ActionScope::kAlways, false, false},
    {"align-to-mesh", "Align to mesh", "Skeleton", "Alt+A", ActionScope::kAlways, false, false},
    {"check", "Check...", "Skeleton", "Alt+C", ActionScope::kAlways, true, false},
    {"review.mode", "Review mode", "Review", "Ctrl+R", ActionScope::kAlways, true, true},
    {"review.show", "Show review marks", "Review", "Alt+M", ActionScope::kAlways, false, true},
    {"review.mark", "Mark reviewed", "Review", "Space", ActionScope::kAlways, false, false},
    {"review.clear", "Clear my review marks", "Review", "Backspace", ActionScope::kAlways, false,
     false},
    {"review.next", "Next unreviewed branch", "Review", "Shift+N", ActionScope::kAlways, true,
     false},
    {"review.next_team", "Next branch nobody reviewed", "Review", "Alt+N", ActionScope::kAlways,
     false, false},
    {"document.members", "Members...", "Document", "", ActionScope::kAlways, false, false},
    {"help.shortcuts", "Shortcuts", "Help", "F1", ActionScope::kAlways, false, false},
};

TEST(ActionCatalogTest, EveryActionKeepsItsIdLabelMenuShortcutAndPlace) {
  const std::vector<ActionSpec>& catalog = ActionCatalog();
  ASSERT_EQ(catalog.size(), std::size(kExpected));
  for (std::size_t i = 0; i < catalog.size(); ++i) {
    const ActionSpec& a = catalog[i];
    const Expected& e = kExpected[i];
    SCOPED_TRACE(e.id);
    EXPECT_EQ(a.id.toStdString(), e.id);
    EXPECT_EQ(a.label.toStdString(), e.label);
    EXPECT_EQ(a.menu.toStdString(), e.menu);
    EXPECT_EQ(a.shortcut.toStdString(), e.shortcut);
    EXPECT_EQ(a.scope, e.scope);
    EXPECT_EQ(a.toolbar, e.toolbar);
    EXPECT_EQ(a.checkable, e.checkable);
    EXPECT_FALSE(a.tip.isEmpty());
    EXPECT_TRUE(static_cast<bool>(a.run)) << "no handler";
    if (a.checkable) {
      EXPECT_TRUE(static_cast<bool>(a.checked)) << "no state";
    }
  }
}

TEST(ActionCatalogTest, NoShortcutServesTwoActionsAtOnce) {
  // A key may serve node mode and branch mode differently (only the current
  // mode's actions are enabled); otherwise each key has one action.
  const std::vector<ActionSpec>& catalog = ActionCatalog();
  for (std::size_t i = 0; i < catalog.size(); ++i)
    for (std::size_t j = i + 1; j < catalog.size(); ++j) {
      const ActionSpec &a = catalog[i], &b = catalog[j];
      if (a.shortcut.isEmpty() || QKeySequence(a.shortcut) != QKeySequence(b.shortcut)) continue;
      const bool disjoint =
          (a.scope == ActionScope::kNodeMode && b.scope == ActionScope::kBranchMode) ||
          (a.scope == ActionScope::kBranchMode && b.scope == ActionScope::kNodeMode);
      EXPECT_TRUE(disjoint) << a.id.toStdString() << " and " << b.id.toStdString() << " share "
                            << a.shortcut.toStdString();
    }
}

TEST(ActionCatalogTest, MenusComeInMenuBarOrder) {
  std::vector<QString> seen;
  for (const ActionSpec& a : ActionCatalog())
    if (seen.empty() || seen.back() != a.menu) seen.push_back(a.menu);
  EXPECT_EQ(seen, ActionMenus());
}

TEST(ActionCatalogTest, EveryOperationHasItsActionFromTheDescriptor) {
  // Every action has a desktop tooltip (its own, which speaks of the
  // selection, or the operation's summary when its file gives none); none
  // names a CLI option.
  for (const v1::Operation& op : v1::Operations()) {
    SCOPED_TRACE(op.name());
    const ActionSpec* a = FindAction(op.name());
    ASSERT_NE(a, nullptr) << "the desktop has no action";
    EXPECT_EQ(a->operation, &op);
    if (a->menu != QLatin1String("Edit")) {
      const char* menu = op.info.group() == v1::OPERATION_GROUP_NODE     ? "Node"
                         : op.info.group() == v1::OPERATION_GROUP_BRANCH ? "Branch"
                                                                         : "Skeleton";
      EXPECT_EQ(a->menu.toStdString(), menu);
    }
    EXPECT_FALSE(a->tip.isEmpty());
    EXPECT_FALSE(a->tip.contains(QStringLiteral("--"))) << a->tip.toStdString();
  }
  // The second actions of an operation name it.
  EXPECT_EQ(FindAction("paste.rotated")->operation, v1::FindOperation("paste"));
  EXPECT_EQ(FindAction("radius.grow")->operation, v1::FindOperation("set-radius"));
  EXPECT_EQ(FindAction("check")->operation, nullptr);
  // The annotation operations have their own files, with shortcuts (a
  // generic action has none); selecting by type or tag and colouring by type
  // are the desktop's own actions.
  for (const char* id : {"set-type", "tag", "untag", "lock", "unlock"}) {
    SCOPED_TRACE(id);
    ASSERT_NE(FindAction(id), nullptr);
    EXPECT_EQ(FindAction(id)->operation, v1::FindOperation(id));
    EXPECT_FALSE(FindAction(id)->shortcut.isEmpty());
  }
  for (const char* id : {"select.type", "select.tag", "view.color_by_type"}) {
    SCOPED_TRACE(id);
    ASSERT_NE(FindAction(id), nullptr);
    EXPECT_EQ(FindAction(id)->operation, nullptr);
  }
  EXPECT_EQ(FindAction("no-such-action"), nullptr);
}

TEST(ActionCatalogTest, AnOperationWithoutAnActionFileGetsAGenericOne) {
  for (const v1::Operation& op : v1::Operations()) {
    SCOPED_TRACE(op.name());
    ActionSpec a = GenericAction(op);
    EXPECT_EQ(a.id.toStdString(), op.name());
    EXPECT_EQ(a.operation, &op);
    EXPECT_FALSE(a.label.isEmpty());
    EXPECT_TRUE(static_cast<bool>(a.run));
  }
  EXPECT_EQ(GenericAction(*v1::FindOperation("align-to-mesh")).label, QStringLiteral("Align to mesh"));
  EXPECT_EQ(GenericAction(*v1::FindOperation("cleanup-clusters")).label,
            QStringLiteral("Cleanup clusters..."));
}

TEST(ActionCatalogTest, TheImportTooltipNamesTheDescriptorsFormats) {
  const ActionSpec* a = FindAction("file.import");
  ASSERT_NE(a, nullptr);
  for (v1::SkeletonFormat f : v1::Formats())
    EXPECT_TRUE(a->tip.contains(QString::fromStdString(v1::FormatName(f)))) << v1::FormatName(f);
  EXPECT_EQ(ActionTooltip(*FindAction("remove")).left(13), QStringLiteral("Remove (Del):"));
}

// The list of the protection control ("Keep these types:"): numbers and the
// NodeType names in any case and spelling, repeats once; anything else, or
// nothing, is refused with the offending item.
TEST(TypeListTest, NumbersAndNamesInAnySpelling) {
  using Types = std::vector<std::uint32_t>;
  EXPECT_EQ(ParseTypeList(QStringLiteral("1")), Types{1});
  EXPECT_EQ(ParseTypeList(QStringLiteral(" soma , Axon,basal dendrite")), (Types{1, 2, 3}));
  EXPECT_EQ(ParseTypeList(QStringLiteral("APICAL_DENDRITE, fork-point, end point, undefined")),
            (Types{4, 5, 6, 0}));
  EXPECT_EQ(ParseTypeList(QStringLiteral("12, 1, soma, 12,")), (Types{12, 1}));
  QString error;
  EXPECT_EQ(ParseTypeList(QStringLiteral("1, dendrite"), &error), std::nullopt);
  EXPECT_TRUE(error.contains(QStringLiteral("\"dendrite\""))) << error.toStdString();
  EXPECT_EQ(ParseTypeList(QStringLiteral("-1"), &error), std::nullopt);
  EXPECT_EQ(ParseTypeList(QStringLiteral(" , "), &error), std::nullopt);
  EXPECT_EQ(error, QStringLiteral("no type given"));
}

}  // namespace
}  // namespace skeletonlab::desktop

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QGuiApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
