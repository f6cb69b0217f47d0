#include "client/desktop/tools/commander.h"

#include "client/desktop/model/error_text.h"
#include "client/desktop/model/review_marks.h"

namespace skeletonlab::desktop {

Commander::Commander(Session* session, DocumentModel* model, QObject* parent)
    : QObject(parent), session_(session), model_(model) {}

namespace {
// The notice of an applied batch: the last report's summary (or the
// revision), and the nodes kept as they were because they are locked or of a
// protected type.
QString Notice(const QString& label, const v1::ApplyCommandsResponse& r) {
  QString summary;
  std::size_t kept = 0;
  for (const v1::OpReport& rep : r.reports()) {
    if (!rep.summary().empty()) summary = QString::fromStdString(rep.summary());
    kept += std::size_t(rep.kept_size());
  }
  QString text = summary.isEmpty() ? QStringLiteral("%1: revision %2").arg(label).arg(r.revision())
                                   : QStringLiteral("%1: %2").arg(label, summary);
  if (kept)
    text +=
        QStringLiteral(" (%1 kept as %2: locked or of a protected type)")
            .arg(Counted(kept, "node", "nodes"), kept == 1 ? QStringLiteral("it was") : QStringLiteral("they were"));
  return text;
}
}  // namespace

void Commander::Report(const client::Error& e, const QString& label) {
  emit error(ReadableError(e, label), e.nodes);
}

void Commander::Apply(std::vector<v1::Command> commands, const QString& label, ApplyOptions options,
                      ApplyDone done) {
  if (model_->document().isEmpty()) return;
  v1::ApplyCommandsRequest req;
  req.set_document(model_->document().toStdString());
  for (v1::Command& c : commands) *req.add_commands() = std::move(c);
  req.set_merge_key(options.merge_key);
  req.set_validate_only(options.validate_only);
  ++in_flight_;
  session_->Edit<v1::ApplyCommandsResponse>(
      [req](client::Client& c) { return c.ApplyCommands(req); }, this,
      [this, label, options, done](client::Result<v1::ApplyCommandsResponse> r) {
        --in_flight_;
        if (!r.ok() && !options.quiet) Report(r.error(), label);
        if (r.ok() && !options.validate_only && !options.quiet) emit info(Notice(label, *r));
        if (done) done(r);
        emit answered();
      });
}

Job* Commander::ApplyLong(std::vector<v1::Command> commands, const QString& label, ApplyDone done) {
  if (model_->document().isEmpty()) return nullptr;
  v1::ApplyCommandsRequest req;
  req.set_document(model_->document().toStdString());
  for (v1::Command& c : commands) *req.add_commands() = std::move(c);
  ++in_flight_;
  return session_->Long<v1::ApplyCommandsResponse>(
      label,
      [req](client::Client& c, Job* job) {
        client::CallOptions call;
        call.cancel = job->token();
        return c.ApplyCommandsWithProgress(
            req,
            [job](const v1::Progress& p) {
              job->ReportProgress(p.fraction(), QString::fromStdString(p.stage()));
            },
            call);
      },
      this,
      [this, label, done](client::Result<v1::ApplyCommandsResponse> r) {
        --in_flight_;
        if (!r.ok()) {
          if (r.error().code == grpc::StatusCode::CANCELLED)
            emit info(QStringLiteral("%1 cancelled; nothing was changed").arg(label));
          else
            Report(r.error(), label);
        } else {
          emit info(Notice(label, *r));
        }
        if (done) done(r);
        emit answered();
      });
}

void Commander::Undo() {
  if (model_->document().isEmpty()) return;
  v1::UndoRequest req;
  req.set_document(model_->document().toStdString());
  ++in_flight_;
  session_->Edit<v1::UndoResponse>([req](client::Client& c) { return c.Undo(req); }, this,
                                   [this](client::Result<v1::UndoResponse> r) {
                                     --in_flight_;
                                     if (!r.ok())
                                       Report(r.error(), QStringLiteral("Undo"));
                                     else
                                       emit info(QStringLiteral("Undid %1 (revision %2)")
                                                     .arg(QString::fromStdString(r->op()))
                                                     .arg(r->step_revision()));
                                     emit answered();
                                   });
}

void Commander::Redo() {
  if (model_->document().isEmpty()) return;
  v1::UndoRequest req;
  req.set_document(model_->document().toStdString());
  ++in_flight_;
  session_->Edit<v1::UndoResponse>([req](client::Client& c) { return c.Redo(req); }, this,
                                   [this](client::Result<v1::UndoResponse> r) {
                                     --in_flight_;
                                     if (!r.ok())
                                       Report(r.error(), QStringLiteral("Redo"));
                                     else
                                       emit info(QStringLiteral("Redid %1 (revision %2)")
                                                     .arg(QString::fromStdString(r->op()))
                                                     .arg(r->step_revision()));
                                     emit answered();
                                   });
}

void Commander::SelectionCall(std::function<client::Result<v1::Selection>(client::Client&)> call,
                              const QString& label) {
  if (model_->document().isEmpty()) return;
  model_->BeginSelectionRequest();
  ++in_flight_;
  session_->Edit<v1::Selection>(std::move(call), this,
                                [this, label](client::Result<v1::Selection> r) {
                                  --in_flight_;
                                  model_->EndSelectionRequest();
                                  if (!r.ok())
                                    Report(r.error(), label);
                                  else
                                    model_->SetOwnSelection(*r);
                                  emit answered();
                                });
}

void Commander::Select(v1::SetSelectionRequest request) {
  request.set_document(model_->document().toStdString());
  SelectionCall([request](client::Client& c) { return c.SetSelection(request); },
                QStringLiteral("Select"));
}

void Commander::SelectNodes(std::vector<std::uint64_t> nodes, v1::SetSelectionRequest::Mode mode) {
  v1::SetSelectionRequest req;
  if (nodes.empty() && mode == v1::SetSelectionRequest::REPLACE) {
    SelectNone();
    return;
  }
  if (nodes.empty()) return;
  req.set_mode(mode);
  for (std::uint64_t n : nodes) req.add_nodes(n);
  Select(std::move(req));
}

void Commander::SelectBranches(std::vector<LinkPair> branches, v1::SetSelectionRequest::Mode mode) {
  if (branches.empty() && mode == v1::SetSelectionRequest::REPLACE) {
    SelectNone();
    return;
  }
  if (branches.empty()) return;
  v1::SetSelectionRequest req;
  req.set_mode(mode);
  for (const LinkPair& l : branches) {
    v1::Link* link = req.add_branches();
    link->set_a(l.first);
    link->set_b(l.second);
  }
  Select(std::move(req));
}

void Commander::SelectNone() {
  v1::SetSelectionRequest req;
  req.set_none(true);
  Select(std::move(req));
}

void Commander::SelectAll(bool branches) {
  v1::SetSelectionRequest req;
  req.set_mode(v1::SetSelectionRequest::REPLACE);
  if (branches)
    req.set_all_branches(true);
  else
    req.set_all(true);
  Select(std::move(req));
}

void Commander::UndoSelection() {
  v1::SelectionHistoryRequest req;
  req.set_document(model_->document().toStdString());
  SelectionCall([req](client::Client& c) { return c.UndoSelection(req); },
                QStringLiteral("Undo selection"));
}

void Commander::RedoSelection() {
  v1::SelectionHistoryRequest req;
  req.set_document(model_->document().toStdString());
  SelectionCall([req](client::Client& c) { return c.RedoSelection(req); },
                QStringLiteral("Redo selection"));
}

void Commander::FetchSelection() {
  v1::SelectionHistoryRequest req;
  req.set_document(model_->document().toStdString());
  SelectionCall([req](client::Client& c) { return c.GetSelection(req); },
                QStringLiteral("Reading the selection"));
}

void Commander::ReviewCall(v1::ReviewRequest request, bool clear, const QString& label,
                           ReviewDone done) {
  if (model_->document().isEmpty()) return;
  request.set_document(model_->document().toStdString());
  ++in_flight_;
  // On the edit lane: marks follow the edits made before them.
  session_->Edit<v1::ReviewStatus>(
      [request, clear](client::Client& c) {
        return clear ? c.ClearReview(request) : c.MarkReviewed(request);
      },
      this,
      [this, clear, label, done](client::Result<v1::ReviewStatus> r) {
        --in_flight_;
        if (!r.ok()) {
          Report(r.error(), label);
        } else {
          model_->review()->Adopt(*r);
          const std::size_t n = std::size_t(r->changed_size());
          QString what =
              n == 0 ? (clear ? QStringLiteral("%1: none of your marks were there")
                              : QStringLiteral("%1: already reviewed by you at this revision"))
                           .arg(label)
              : clear ? QStringLiteral("%1: cleared your marks on %2")
                            .arg(label, Counted(n, "node", "nodes"))
                      : QStringLiteral("%1: %2 marked reviewed at revision %3")
                            .arg(label, Counted(n, "node", "nodes"))
                            .arg(r->revision());
          QString coverage = model_->review()->CoverageText(session_->user());
          emit info(coverage.isEmpty() ? what : QStringLiteral("%1 (%2)").arg(what, coverage));
        }
        if (done) done(r);
        emit answered();
      });
}

void Commander::MarkReviewed(v1::ReviewRequest request, const QString& label, ReviewDone done) {
  ReviewCall(std::move(request), false, label, std::move(done));
}

void Commander::ClearReview(v1::ReviewRequest request, const QString& label, ReviewDone done) {
  ReviewCall(std::move(request), true, label, std::move(done));
}

void Commander::NextUnreviewed(bool team,
                               std::function<void(const v1::NextUnreviewedResponse&)> done) {
  if (model_->document().isEmpty()) return;
  v1::NextUnreviewedRequest req;
  req.set_document(model_->document().toStdString());
  req.set_team(team);
  ++in_flight_;
  const std::string document = req.document();
  session_->Read<v1::NextUnreviewedResponse>(
      [req](client::Client& c) { return c.NextUnreviewed(req); }, this,
      [this, document, team, done](client::Result<v1::NextUnreviewedResponse> r) {
        --in_flight_;
        if (!r.ok())
          Report(r.error(), team ? QStringLiteral("Next unreviewed (team)")
                                 : QStringLiteral("Next unreviewed"));
        else if (document == model_->document().toStdString() && done)
          done(*r);
        emit answered();
      });
}

}  // namespace skeletonlab::desktop
