// align-to-mesh (mesh): the skeleton's centroid, axes and extent to the
// mesh's (a starting point for transform-all).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

const ActionRegistration kAlignToMesh{{
    .id = "align-to-mesh",
    .label = "Align to mesh",
    .shortcut = "Alt+A",
    .tip = "Match the skeleton's centroid, axes and extent to the mesh (a starting point)",
    .order = 60,
    .run =
        [](ActionContext& c) {
          v1::Command cmd;
          cmd.mutable_align_to_mesh();
          c.Send({cmd}, QStringLiteral("Align to mesh"), true);
        },
}};

}  // namespace
}  // namespace skeletonlab::desktop
