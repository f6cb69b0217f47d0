// MainWindow: the editor's window. Menus and a toolbar built from the action
// catalogue (tools/operations.h), the viewport in the middle with the message
// bar above it, docks for history, comments and presence, and a status bar
// with the connection, the revision, the counts, the mode and the progress of
// long operations.
//
// Every action gathers what it needs from the selection, asks a dialog where
// the operation needs a choice (opened with open(): the window stays live),
// builds the commands and hands them to the Commander. Nothing is edited
// locally: the result arrives through the change feed.
//
// Thread-safety: interface thread only.
#pragma once

#include <QLabel>
#include <QMainWindow>
#include <QMap>
#include <memory>

#include "client/desktop/model/document_model.h"
#include "client/desktop/model/session.h"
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
  ProgressPanel* progress() const { return progress_; }
  QAction* action(const QString& id) const { return actions_.value(id); }
  // Runs an action by id as its menu entry would.
  void Trigger(const QString& id);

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
  void UpdateStatus();
  void CheckReady();
  void ShowError(const QString& text, const std::vector<std::uint64_t>& nodes = {});

  // Selection helpers.
  std::vector<std::uint64_t> SelectedNodes() const;  // sorted
  std::vector<LinkPair> SelectedBranches() const;
  bool NeedNodes(std::size_t min, std::size_t max, const QString& what);
  bool NeedBranches(const QString& what);
  QVector3D Centroid(const std::vector<std::uint64_t>& nodes) const;

  // Handlers.
  void DoConnectDialog();
  void DoOpenDialog();
  void DoImport();
  void DoExport();
  void DoAttachMesh();
  void DoExtract();
  void DoPicture();
  void DoRemove();
  void DoRemoveBranching(std::uint64_t node);
  void DoMidpoint();
  void DoSlide();
  void DoTwoNodes(const char* op);
  void DoMerge();
  void DoArticulation();
  void DoSetRadius();
  void DoScaleRadius(double factor);
  void DoMoveBy();
  void DoTransform();
  void DoCopy();
  void DoPaste(bool rotated);
  void DoComment();
  void DoSelectKind(v1::NodeKind kind);
  void DoPrune();
  void DoRemoveBranch();
  void DoRemoveSpurious();
  void DoResample();
  void DoApproximate();
  void DoSmooth();
  void DoCleanupClusters();
  void DoFixExternal();
  void DoRecenter();
  void DoEstimateRadii();
  void DoPose();
  void DoTransformAll();
  void DoAlignToMesh();
  void DoCheck();
  // Sends a batch: skeleton-wide ones through the progress stream.
  void Send(std::vector<v1::Command> commands, const QString& label, bool long_running);

  Session* session_;
  DocumentModel* model_;
  Commander* commander_;
  Viewport* viewport_;
  MessageBar* messages_;
  HistoryPanel* history_;
  CommentsPanel* comments_;
  PresencePanel* presence_;
  ProgressPanel* progress_;
  QMap<QString, QAction*> actions_;
  QLabel *status_connection_, *status_document_, *status_counts_, *status_mode_, *status_hover_;
  bool ready_emitted_ = false;
};

}  // namespace skeletonlab::desktop
