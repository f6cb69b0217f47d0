// pose: rotates a limb rigidly about its nearest articulation, from the
// selected articulation or leaf (node mode, in the Skeleton menu).
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, 1, QStringLiteral("Pose (an articulation or a leaf)"))) return;
  std::uint64_t node = c.SelectedNodes()[0];
  auto* d = c.Form(
      QStringLiteral("pose"), QStringLiteral("Pose from node %1").arg(node),
      QStringLiteral("Rotates the part of the limb beyond the pivot rigidly; the pivot is the "
                     "nearest articulation towards the branching end, else the branching end."));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 0, 1));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 30, -3600, 3600, 3);
  c.Open(d, [&c, d, node] {
    v1::Command cmd;
    cmd.mutable_pose()->set_node(node);
    *cmd.mutable_pose()->mutable_rotation() =
        AxisAngle(d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")));
    c.Send({cmd}, QStringLiteral("Pose"));
  });
}

const ActionRegistration kPose{{
    .id = "pose",
    .label = "Pose...",
    .shortcut = "Alt+P",
    .tip = "Rotate a limb rigidly about its nearest articulation (select an "
           "articulation or a leaf)",
    .scope = ActionScope::kNodeMode,
    .order = 40,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
