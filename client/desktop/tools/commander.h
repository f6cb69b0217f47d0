// Commander: the one path from the interface to the server for the open
// document. Gestures, menu actions and dialogs call it; it builds the
// requests, sends them on the Session's lanes (edits in order, long ones with
// a progress job) and turns refusals into readable messages.
//
//   commander.Apply({cmd}, "Remove");                       // one revision
//   commander.Apply({cmd}, "Move", {.merge_key = key});     // one drag step
//   commander.ApplyLong({cmd}, "Recenter");                 // progress, cancel
//   commander.Select(request);  commander.Undo();  commander.UndoSelection();
//   commander.MarkReviewed(request, "Mark reviewed");  commander.NextUnreviewed(false, done);
//
// Results arrive through callbacks and signals on the interface thread. The
// skeleton shown is always the change feed's: a successful command is not
// applied locally, its delta comes back through the replica.
//
// Thread-safety: interface thread only.
#pragma once

#include <QObject>
#include <QString>
#include <functional>
#include <string>
#include <vector>

#include "client/desktop/model/document_model.h"
#include "client/desktop/model/session.h"

namespace skeletonlab::desktop {

// How a batch is sent.
struct ApplyOptions {
  std::string merge_key;  // consecutive batches with one key are one undo step
  bool validate_only = false;
  bool quiet = false;  // no error or info signal (the caller reports)
};

class Commander : public QObject {
  Q_OBJECT
 public:
  using ApplyOptions = ::skeletonlab::desktop::ApplyOptions;
  using ApplyDone = std::function<void(const client::Result<v1::ApplyCommandsResponse>&)>;

  Commander(Session* session, DocumentModel* model, QObject* parent = nullptr);

  Session* session() const { return session_; }
  DocumentModel* model() const { return model_; }

  // Sends a batch as one revision; `label` names it in messages.
  void Apply(std::vector<v1::Command> commands, const QString& label, ApplyOptions options = {},
             ApplyDone done = {});
  // The same through the progress stream, shown as a job with Cancel.
  Job* ApplyLong(std::vector<v1::Command> commands, const QString& label, ApplyDone done = {});

  void Undo();
  void Redo();

  // Selection (each call one step of the caller's selection history).
  void Select(v1::SetSelectionRequest request);
  void SelectNodes(std::vector<std::uint64_t> nodes, v1::SetSelectionRequest::Mode mode);
  void SelectBranches(std::vector<LinkPair> branches, v1::SetSelectionRequest::Mode mode);
  void SelectNone();
  void SelectAll(bool branches);
  void UndoSelection();
  void RedoSelection();
  // Reads the caller's selection (and learns the caller's user name).
  void FetchSelection();

  // Review marks (annotations: no revision; a viewer may review). The
  // request's document is set here; the answer's counts go to the model's
  // ReviewTracker, a refusal to error(). `done` runs after that (ok or not).
  using ReviewDone = std::function<void(const client::Result<v1::ReviewStatus>&)>;
  void MarkReviewed(v1::ReviewRequest request, const QString& label, ReviewDone done = {});
  void ClearReview(v1::ReviewRequest request, const QString& label, ReviewDone done = {});
  // The first branch with nodes the caller (`team`: anyone) has no fresh
  // mark on. A refusal goes to error() and `done` is not called.
  void NextUnreviewed(bool team, std::function<void(const v1::NextUnreviewedResponse&)> done);

  // Counts of commands sent and answered, for tests and the status bar.
  int in_flight() const { return in_flight_; }

 signals:
  // A readable refusal; `nodes` are the offending nodes (to flash in the view).
  void error(const QString& message, const std::vector<std::uint64_t>& nodes);
  void info(const QString& message);
  // A command or undo/redo answered (ok or not).
  void answered();

 private:
  void Report(const client::Error& e, const QString& label);
  void SelectionCall(std::function<client::Result<v1::Selection>(client::Client&)> call,
                     const QString& label);
  void ReviewCall(v1::ReviewRequest request, bool clear, const QString& label, ReviewDone done);

  Session* session_;
  DocumentModel* model_;
  int in_flight_ = 0;
};

}  // namespace skeletonlab::desktop
