// cleanup-clusters: thins the nodes crowded around branching nodes.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  auto* d = c.Form(
      QStringLiteral("cleanup-clusters"), QStringLiteral("Clean up clusters"),
      QStringLiteral("Thins the nodes crowded around branching nodes (closer than scale x the sum "
                     "of their radii), the usual debris of automatic extraction."));
  d->AddOptionalDouble(QStringLiteral("scale"), QStringLiteral("Scale"), 0.85, 0, 100,
                       QStringLiteral("default (0.85)"), 3);
  AddProtection(d);
  c.Open(d, [&c, d] {
    v1::Command cmd;
    auto* op = cmd.mutable_cleanup_clusters();
    if (auto s = d->OptionalDouble(QStringLiteral("scale"))) op->set_scale(*s);
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Clean up clusters"), true);
  });
}

const ActionRegistration kCleanupClusters{{
    .id = "cleanup-clusters",
    .label = "Clean up clusters...",
    .shortcut = "C",
    .tip = "Thin the clusters of nodes crowded around branching nodes",
    .order = 70,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
