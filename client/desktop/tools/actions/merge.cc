// merge: two selected nodes into one, at the midpoint or at either node.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

v1::Command Merge(std::uint64_t a, std::uint64_t b, v1::MergeOp::Position position) {
  v1::Command c;
  c.mutable_merge()->set_a(a);
  c.mutable_merge()->set_b(b);
  c.mutable_merge()->set_position(position);
  return c;
}

void Run(ActionContext& c) {
  if (!c.NeedNodes(2, 2, QStringLiteral("Merge"))) return;
  auto n = c.SelectedNodes();
  auto* d = c.Form(
      QStringLiteral("merge"), QStringLiteral("Merge nodes %1 and %2").arg(n[0]).arg(n[1]),
      QStringLiteral("The two nodes become one, which keeps every link of both (this may close a "
                     "loop or join two components)."));
  // Keeping either node's place is KEEP_A with that node first.
  d->AddChoice(QStringLiteral("position"), QStringLiteral("The merged node lies"),
               {QStringLiteral("at the midpoint (keeps id %1)").arg(n[0]),
                QStringLiteral("at node %1 (keeps its id)").arg(n[0]),
                QStringLiteral("at node %1 (keeps its id)").arg(n[1])});
  c.Open(d, [&c, d, n] {
    int choice = d->Choice(QStringLiteral("position"));
    c.Send({choice == 2   ? Merge(n[1], n[0], v1::MergeOp::KEEP_A)
            : choice == 1 ? Merge(n[0], n[1], v1::MergeOp::KEEP_A)
                          : Merge(n[0], n[1], v1::MergeOp::MIDPOINT)},
           QStringLiteral("Merge"));
  });
}

const ActionRegistration kMerge{{
    .id = "merge",
    .label = "Merge...",
    .shortcut = "M",
    .tip = "Merge two selected nodes into one",
    .order = 70,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
