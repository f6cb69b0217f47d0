// articulation: a toggle. Marks the selected joints, or unmarks them when
// they all are articulations already.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Articulation"))) return;
  auto n = c.SelectedNodes();
  bool all_on = std::all_of(n.begin(), n.end(),
                            [&c](std::uint64_t id) { return c.mirror().Articulation(id); });
  v1::Command cmd;
  AddNodes(cmd.mutable_articulation(), n);
  cmd.mutable_articulation()->set_on(!all_on);
  c.Send({cmd}, all_on ? QStringLiteral("Articulation off") : QStringLiteral("Articulation on"));
}

const ActionRegistration kArticulation{{
    .id = "articulation",
    .label = "Articulation",
    .shortcut = "J",
    .tip = "Mark the selected joints as articulations (or unmark them)",
    .order = 80,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
