// The View menu: the mode (what a click selects and which operations are
// enabled), the handle, the camera presets, framing (the whole document, the
// selection) and zoom, and what is drawn (balls, the colours by kind or by
// type, the mesh and its outline).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

using Mode = Interaction::Mode;
using Handle = Interaction::Handle;

ActionHandler SetHandle(Handle h) {
  return [h](ActionContext& c) { c.interaction()->SetHandle(h); };
}
ActionState HandleIs(Handle h) {
  return [h](const ActionContext& c) { return c.interaction()->handle() == h; };
}
ActionHandler Preset(Camera::Preset p) {
  return [p](ActionContext& c) { c.viewport()->SetPreset(p); };
}
// A drawing option follows its checkable action.
ActionHandler Toggle(const char* id, bool Renderer::Options::*option) {
  return [id, option](ActionContext& c) {
    c.viewport()->options().*option = c.action(QString::fromUtf8(id))->isChecked();
    c.viewport()->update();
  };
}
ActionState Shows(bool Renderer::Options::*option) {
  return [option](const ActionContext& c) { return c.viewport()->options().*option; };
}

const ActionRegistration kNodeMode{{
    .id = "mode.node",
    .label = "Node mode",
    .menu = "View",
    .shortcut = "N",
    .tip = "Operations on selected nodes",
    .order = 10,
    .toolbar = true,
    .checkable = true,
    .run = [](ActionContext& c) { c.interaction()->SetMode(Mode::kNode); },
    .checked = [](const ActionContext& c) { return c.node_mode(); },
}};
const ActionRegistration kBranchMode{{
    .id = "mode.branch",
    .label = "Branch mode",
    .menu = "View",
    .shortcut = "B",
    .tip = "Operations on selected branches",
    .order = 20,
    .toolbar = true,
    .checkable = true,
    .run = [](ActionContext& c) { c.interaction()->SetMode(Mode::kBranch); },
    .checked = [](const ActionContext& c) { return !c.node_mode(); },
}};
const ActionRegistration kToggleMode{{
    .id = "mode.toggle",
    .label = "Switch mode",
    .menu = "View",
    .shortcut = "Tab",
    .tip = "Switch between node and branch mode",
    .order = 30,
    .run =
        [](ActionContext& c) {
          c.interaction()->SetMode(c.node_mode() ? Mode::kBranch : Mode::kNode);
        },
}};
const ActionRegistration kNoHandle{{
    .id = "handle.none",
    .label = "Select tool",
    .menu = "View",
    .shortcut = "Q",
    .tip = "Click and rubber band select; no handle",
    .order = 40,
    .toolbar = true,
    .checkable = true,
    .run = SetHandle(Handle::kNone),
    .checked = HandleIs(Handle::kNone),
}};
const ActionRegistration kMoveHandle{{
    .id = "handle.move",
    .label = "Move handle",
    .menu = "View",
    .shortcut = "W",
    .tip = "Drag the arrows to move the selection (one undo step per drag)",
    .order = 50,
    .toolbar = true,
    .checkable = true,
    .run = SetHandle(Handle::kMove),
    .checked = HandleIs(Handle::kMove),
}};
const ActionRegistration kRotateHandle{{
    .id = "handle.rotate",
    .label = "Rotate handle",
    .menu = "View",
    .shortcut = "E",
    .tip = "Drag the rings to rotate the selection about its centre",
    .order = 60,
    .toolbar = true,
    .checkable = true,
    .run = SetHandle(Handle::kRotate),
    .checked = HandleIs(Handle::kRotate),
}};
const ActionRegistration kFront{{
    .id = "view.front",
    .label = "Front view",
    .menu = "View",
    .shortcut = "1",
    .tip = "Look from the front (+z)",
    .order = 70,
    .toolbar = true,
    .run = Preset(Camera::Preset::kFront),
}};
const ActionRegistration kSide{{
    .id = "view.side",
    .label = "Side view",
    .menu = "View",
    .shortcut = "2",
    .tip = "Look from the side (+x)",
    .order = 80,
    .toolbar = true,
    .run = Preset(Camera::Preset::kSide),
}};
const ActionRegistration kTop{{
    .id = "view.top",
    .label = "Top view",
    .menu = "View",
    .shortcut = "3",
    .tip = "Look from the top (+y)",
    .order = 90,
    .toolbar = true,
    .run = Preset(Camera::Preset::kTop),
}};
const ActionRegistration kFit{{
    .id = "view.fit",
    .label = "Fit",
    .menu = "View",
    .shortcut = "F",
    .tip = "Show the whole document (a few far outlying nodes aside)",
    .order = 100,
    .toolbar = true,
    .run =
        [](ActionContext& c) {
          std::size_t left_out = c.viewport()->Fit();
          if (left_out > 0)
            c.Info(QStringLiteral("%1 far outlying node%2 left out of the view, so that the rest "
                                  "is not a clump (Ctrl+A, Shift+F frames every node)")
                       .arg(left_out)
                       .arg(left_out == 1 ? QString() : QStringLiteral("s")));
        },
}};
const ActionRegistration kFrameSelection{{
    .id = "view.frame_selection",
    .label = "Frame selection",
    .menu = "View",
    .shortcut = "Shift+F",
    .tip = "Bring the selected nodes and branches to fill the view",
    .order = 101,
    .toolbar = true,
    .run =
        [](ActionContext& c) {
          if (!c.viewport()->FrameSelection())
            c.Info(QStringLiteral("Nothing selected to frame (F shows the whole document)"));
        },
}};
constexpr double kZoomStep = 1.25;
const ActionRegistration kZoomIn{{
    .id = "view.zoom_in",
    .label = "Zoom in",
    .menu = "View",
    .shortcut = "+",
    .tip = "Come closer (1.25 times), about the view's centre",
    .order = 102,
    .run = [](ActionContext& c) { c.viewport()->ZoomBy(kZoomStep); },
}};
const ActionRegistration kZoomOut{{
    .id = "view.zoom_out",
    .label = "Zoom out",
    .menu = "View",
    .shortcut = "-",
    .tip = "Step back (1.25 times), about the view's centre",
    .order = 103,
    .run = [](ActionContext& c) { c.viewport()->ZoomBy(1 / kZoomStep); },
}};
const ActionRegistration kBalls{{
    .id = "view.balls",
    .label = "Show balls",
    .menu = "View",
    .shortcut = "O",
    .tip = "Show each node's ball (its radius), translucent",
    .order = 110,
    .toolbar = true,
    .checkable = true,
    .run = Toggle("view.balls", &Renderer::Options::show_balls),
    .checked = Shows(&Renderer::Options::show_balls),
}};
const ActionRegistration kColorByType{{
    .id = "view.color_by_type",
    .label = "Colour by type",
    .menu = "View",
    .shortcut = "V",
    .tip = "Colour nodes and links by SWC type (soma, axon, dendrites...) instead of by kind, "
           "with a legend",
    .order = 115,
    .toolbar = true,
    .checkable = true,
    .run = Toggle("view.color_by_type", &Renderer::Options::color_by_type),
    .checked = Shows(&Renderer::Options::color_by_type),
}};
const ActionRegistration kMesh{{
    .id = "view.mesh",
    .label = "Show mesh",
    .menu = "View",
    .shortcut = "H",
    .tip = "Show the document's mesh",
    .order = 120,
    .toolbar = true,
    .checkable = true,
    .run = Toggle("view.mesh", &Renderer::Options::show_mesh),
    .checked = Shows(&Renderer::Options::show_mesh),
}};
const ActionRegistration kWireframe{{
    .id = "view.wireframe",
    .label = "Mesh as wireframe",
    .menu = "View",
    .shortcut = "Shift+H",
    .tip = "Draw the mesh as a wireframe instead of a shaded surface",
    .order = 130,
    .checkable = true,
    .run = Toggle("view.wireframe", &Renderer::Options::mesh_wireframe),
    .checked = Shows(&Renderer::Options::mesh_wireframe),
}};
const ActionRegistration kMeshOutline{{
    .id = "view.mesh_outline",
    .label = "Mesh outline",
    .menu = "View",
    .shortcut = "Alt+H",
    .tip = "Outline the shaded mesh, under the skeleton, so that thin parts stay visible",
    .order = 135,
    .checkable = true,
    .run = Toggle("view.mesh_outline", &Renderer::Options::mesh_outline),
    .checked = Shows(&Renderer::Options::mesh_outline),
}};

}  // namespace
}  // namespace skeletonlab::desktop
