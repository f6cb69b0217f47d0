// MainWindow: the editor's window. Menus and a toolbar built from the action
// catalogue (tools/operations.h; each action and its handler in one file of
// tools/actions/), the viewport in the middle with the message bar above it,
// docks for presence, annotations (tags, types, locks), history and
// comments (the annotations dock says what the selected node carries), and
// a status bar with the connection, the revision, the counts, the mode, the
// review coverage (while review marks are shown) and the progress of long
// operations.
//
// A triggered action runs its handler with the window's ActionContext
// (tools/action_context.h): it gathers what it needs from the selection, asks
// a dialog where the operation needs a choice (opened with open(): the window
// stays live), builds the commands and hands them to the Commander. Nothing
// is edited locally: the result arrives through the change feed.
//
// Thread-safety: interface thread only.
#pragma once

#include <QLabel>
#include <QMainWindow>
#include <QMap>
#include <memory>

#include "client/desktop/model/document_model.h"
#include "client/desktop/model/session.h"
#include "client/desktop/tools/action_context.h"
#include "client/desktop/tools/commander.h"
#include "client/desktop/view/panels.h"
#include "client/desktop/view/viewport.h"

class QAction;

namespace skeletonlab::desktop {

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(client::ConnectionOptions options, QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens the channel; false with a message shown when the options are bad.
  bool Connect();
  void OpenDocument(const QString& id);

  // The document is shown: snapshot in, mesh (if any) downloaded, GL ready.
  bool IsReady() const;

  Session* session() const { return session_; }
  DocumentModel* model() const { return model_; }
  Commander* commander() const { return commander_; }
  Viewport* viewport() const { return viewport_; }
  MessageBar* messages() const { return messages_; }
  HistoryPanel* history() const { return history_; }
  CommentsPanel* comments() const { return comments_; }
  PresencePanel* presence() const { return presence_; }
  AnnotationsPanel* annotations() const { return annotations_; }
  ProgressPanel* progress() const { return progress_; }
  QAction* action(const QString& id) const { return actions_.value(id); }
  // Runs an action by id as its menu entry would.
  void Trigger(const QString& id);
  // A readable message above the view; `nodes` flash in it.
  void ShowError(const QString& text, const std::vector<std::uint64_t>& nodes = {});
  // The status bar and the title again (after a change of connection).
  void UpdateStatus();
  // The review coverage in the status bar ("reviewed: you 80%, team 90%, 3
  // stale"), shown while review marks are.
  QLabel* review_status() const { return status_review_; }

 signals:
  void ready();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void BuildActions();
  void BuildMenus();
  void BuildDocks();
  void BuildStatusBar();
  void UpdateActions();
  void UpdateReviewStatus();
  void CheckReady();

  Session* session_;
  DocumentModel* model_;
  Commander* commander_;
  Viewport* viewport_;
  MessageBar* messages_;
  HistoryPanel* history_;
  CommentsPanel* comments_;
  PresencePanel* presence_;
  AnnotationsPanel* annotations_;
  ProgressPanel* progress_;
  ActionContext context_{this};
  QMap<QString, QAction*> actions_;
  QLabel *status_connection_, *status_document_, *status_counts_, *status_mode_, *status_review_,
      *status_hover_;
  bool ready_emitted_ = false;
};

}  // namespace skeletonlab::desktop
