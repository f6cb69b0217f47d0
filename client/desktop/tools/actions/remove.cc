// remove: the selected nodes. A single branching node asks how to handle its
// links, step by step (RemoveBranchingDialog), with the server's preview.
#include <QPointer>

#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

v1::Command Remove(const std::vector<std::uint64_t>& nodes,
                   std::optional<std::uint64_t> transfer_to) {
  v1::Command c;
  auto* op = c.mutable_remove();
  AddNodes(op, nodes);
  op->set_policy(transfer_to ? v1::RemoveOp::TRANSFER : v1::RemoveOp::DETACH);
  if (transfer_to) op->set_transfer_to(*transfer_to);
  return c;
}

void RemoveBranching(ActionContext& c, std::uint64_t node) {
  const DocumentMirror& m = c.mirror();
  std::vector<std::uint64_t> neighbours = m.Neighbors(node);
  std::sort(neighbours.begin(), neighbours.end());
  Commander* commander = c.commander();
  auto preview = [commander, node](std::optional<std::uint64_t> to,
                                   std::function<void(bool, QString)> done) {
    Commander::ApplyOptions o;
    o.validate_only = true;
    o.quiet = true;
    commander->Apply({Remove({node}, to)}, QStringLiteral("Remove"), o,
                     [done](const client::Result<v1::ApplyCommandsResponse>& r) {
                       if (!r.ok()) {
                         done(false, ReadableError(r.error(), QStringLiteral("This removal")));
                         return;
                       }
                       const v1::Delta& d = r->delta();
                       done(true, QStringLiteral("In all: %1 removed, %2 removed, %3 added, "
                                                 "%4 changed.")
                                      .arg(Counted(d.removed_nodes_size(), "node", "nodes"),
                                           Counted(d.removed_links_size(), "link", "links"),
                                           Counted(d.added_links_size(), "link", "links"),
                                           Counted(d.changed_nodes_size(), "node", "nodes")));
                     });
  };
  auto* d = new RemoveBranchingDialog(node, neighbours, m, preview, c.window());
  Interaction* in = c.interaction();
  Viewport* view = c.viewport();
  // The neighbour being considered is shown as the selection's flash.
  QObject::connect(d, &RemoveBranchingDialog::neighbourChanged, view,
                   [view](std::uint64_t id) { view->Flash({id}); });
  QObject::connect(d, &RemoveBranchingDialog::pickInView, in, [in, d, neighbours] {
    in->BeginPick(
        [neighbours](std::uint64_t id) {
          return std::find(neighbours.begin(), neighbours.end(), id) != neighbours.end();
        },
        [d = QPointer<RemoveBranchingDialog>(d)](std::uint64_t id) {
          if (d) d->ChooseNeighbour(id);
        },
        QStringLiteral("Click the neighbour that receives the links (Esc cancels)"));
  });
  QObject::connect(d, &QDialog::finished, in, &Interaction::CancelPick);
  c.Open(d, [&c, d, node] { c.Send({Remove({node}, d->transfer_to())}, QStringLiteral("Remove")); });
}

void Run(ActionContext& c) {
  std::vector<std::uint64_t> nodes = c.SelectedNodes();
  if (!c.NeedNodes(1, SIZE_MAX, QStringLiteral("Remove"))) return;
  const DocumentMirror& m = c.mirror();
  if (nodes.size() == 1 && m.Has(nodes[0]) && m.Kind(nodes[0]) == NodeKind::kBranching) {
    RemoveBranching(c, nodes[0]);
    return;
  }
  c.Send({Remove(nodes, std::nullopt)}, QStringLiteral("Remove"));
}

const ActionRegistration kRemove{{
    .id = "remove",
    .label = "Remove",
    .shortcut = "Del",
    .tip = "Remove the selected nodes (a branching node asks how to handle its links)",
    .order = 20,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
