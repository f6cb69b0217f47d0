// estimate-radii (mesh): radius = distance to the surface, for the selected
// nodes or all.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  v1::Command cmd;
  AddNodes(cmd.mutable_estimate_radii(), c.SelectedNodes());
  c.Send({cmd}, QStringLiteral("Estimate radii"), true);
}

const ActionRegistration kEstimateRadii{{
    .id = "estimate-radii",
    .label = "Estimate radii",
    .shortcut = "Alt+E",
    .tip = "Radius = distance to the surface, for the selected nodes or all",
    .order = 30,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
