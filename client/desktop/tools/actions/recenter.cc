// recenter (mesh): the selected nodes (or all) to the centre of the mesh's
// cross-section, by one of the four methods.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  auto n = c.SelectedNodes();
  auto* d = c.Form(
      QStringLiteral("recenter"), QStringLiteral("Recenter"),
      QStringLiteral("Moves nodes to the centre of the mesh's section through them (the plane "
                     "facing the local skeletal direction). Needs a closed mesh."));
  d->AddEnum(QStringLiteral("method"), QStringLiteral("Method"), v1::RecenterOp::Method_descriptor(),
             {{v1::RecenterOp::ITERATIVE, QStringLiteral("Iterative (opposite rays)")},
              {v1::RecenterOp::SQEM, QStringLiteral("SQEM (sphere fit)")}});
  QStringList scopes;
  if (!n.empty()) scopes << QStringLiteral("the %1 selected").arg(Counted(n.size(), "node", "nodes"));
  scopes << QStringLiteral("every node");
  d->AddChoice(QStringLiteral("scope"), QStringLiteral("Apply to"), scopes);
  d->AddOptionalInt(QStringLiteral("rays"), QStringLiteral("Rays (iterative)"), 16, 2, 4096,
                    QStringLiteral("default (16)"));
  d->AddOptionalInt(QStringLiteral("iterations"), QStringLiteral("Iterations (iterative)"), 1, 1,
                    1000, QStringLiteral("default (until converged)"));
  d->AddOptionalDouble(QStringLiteral("convergence"),
                       QStringLiteral("Converged below (x radius, iterative)"), 0.01, 0, 1,
                       QStringLiteral("default (0.01)"), 4);
  d->AddOptionalInt(QStringLiteral("max_passes"), QStringLiteral("At most passes (iterative)"), 100,
                    1, 100000, QStringLiteral("default (100)"));
  d->AddOptionalDouble(QStringLiteral("z"), QStringLiteral("Z-score limit (SQEM)"), 1.96, 0, 100,
                       QStringLiteral("default (1.96)"), 3);
  d->AddBool(QStringLiteral("radii"), QStringLiteral("Update radii"), true);
  d->AddBool(QStringLiteral("protect"),
             QStringLiteral("Protect branching zones (nodes inside a branching node's ball)"),
             false);
  AddProtection(d);
  c.Open(d, [&c, d, n] {
    v1::Command cmd;
    auto* op = cmd.mutable_recenter();
    op->set_method(v1::RecenterOp::Method(d->EnumValue(QStringLiteral("method"))));
    if (!n.empty() && d->Choice(QStringLiteral("scope")) == 0) AddNodes(op, n);
    if (auto r = d->OptionalInt(QStringLiteral("rays"))) op->set_rays(std::uint32_t(*r));
    if (auto i = d->OptionalInt(QStringLiteral("iterations"))) op->set_iterations(std::uint32_t(*i));
    if (auto v = d->OptionalDouble(QStringLiteral("convergence"))) op->set_convergence(*v);
    if (auto m = d->OptionalInt(QStringLiteral("max_passes"))) op->set_max_passes(std::uint32_t(*m));
    if (auto z = d->OptionalDouble(QStringLiteral("z"))) op->set_z_score_limit(*z);
    op->set_update_radii(d->Bool(QStringLiteral("radii")));
    op->set_protect_branching_zones(d->Bool(QStringLiteral("protect")));
    SetProtection(d, op);
    c.Send({cmd}, QStringLiteral("Recenter"), true);
  });
}

const ActionRegistration kRecenter{{
    .id = "recenter",
    .label = "Recenter...",
    .shortcut = "Alt+R",
    .tip = "Recenter nodes in the mesh (iterative, ellipse fit, SQEM, cutting plane)",
    .order = 20,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
