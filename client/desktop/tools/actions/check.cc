// check: the server's quality report (CheckDocument) in a dialog whose
// buttons select what it found.
#include "client/desktop/tools/actions/action.h"

namespace skeletonlab::desktop {
namespace {

void Run(ActionContext& c) {
  if (!c.has_document()) return;
  v1::CheckDocumentRequest req;
  req.set_document(c.model()->document().toStdString());
  MainWindow* w = c.window();
  c.session()->Read<v1::CheckReport>(
      [req](client::Client& cl) { return cl.CheckDocument(req); }, w,
      [w](client::Result<v1::CheckReport> r) {
        if (!r.ok()) {
          w->ShowError(ReadableError(r.error(), QStringLiteral("Check")));
          return;
        }
        auto* d = new CheckDialog(*r, w);
        d->setAttribute(Qt::WA_DeleteOnClose);
        Interaction* in = w->viewport()->interaction();
        Commander* commander = w->commander();
        QObject::connect(d, &CheckDialog::selectNodes, w,
                         [in, commander](const std::vector<std::uint64_t>& n) {
                           in->SetMode(Interaction::Mode::kNode);
                           commander->SelectNodes(n, v1::SetSelectionRequest::REPLACE);
                         });
        QObject::connect(d, &CheckDialog::selectBranches, w,
                         [in, commander](const std::vector<LinkPair>& b) {
                           in->SetMode(Interaction::Mode::kBranch);
                           commander->SelectBranches(b, v1::SetSelectionRequest::REPLACE);
                         });
        d->show();
      });
}

const ActionRegistration kCheck{{
    .id = "check",
    .label = "Check...",
    .menu = "Skeleton",
    .shortcut = "Alt+C",
    .tip = "Quality report: kinds, branches, components, nodes outside, spurious candidates",
    .order = 70,
    .toolbar = true,
    .run = Run,
}};

}  // namespace
}  // namespace skeletonlab::desktop
