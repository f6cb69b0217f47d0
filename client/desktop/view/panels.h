// Docked panels and bars around the viewport:
//   HistoryPanel   every revision (number, author, operation, time, summary),
//                  newest first, kept current by the change feed; Restore
//                  makes the chosen revision current as a new one
//   CommentsPanel  review comments (anchor, author, text, state); add on the
//                  selection, edit, resolve or reopen, delete; double-click
//                  goes to the anchor
//   PresencePanel  who has the document open, in their colour, and what they
//                  have selected
//   MessageBar     the last refusal or notice, readable, above the view
//   ProgressPanel  long operations with a progress bar and Cancel, in the
//                  status bar
#pragma once

#include <QFrame>
#include <QWidget>

#include "client/desktop/model/document_model.h"
#include "client/desktop/tools/commander.h"

class QCheckBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTreeWidget;
class QHBoxLayout;
class QTimer;

namespace skeletonlab::desktop {

class HistoryPanel : public QWidget {
  Q_OBJECT
 public:
  HistoryPanel(Commander* commander, QWidget* parent = nullptr);
  void Reload();
  QTreeWidget* tree() const { return tree_; }
  // Restores the selected row's revision.
  void RestoreSelected();

 private:
  void Append(const ChangeInfo& info);
  Commander* commander_;
  QTreeWidget* tree_;
  QPushButton* restore_;
  std::uint64_t newest_ = 0;
};

class CommentsPanel : public QWidget {
  Q_OBJECT
 public:
  CommentsPanel(Commander* commander, QWidget* parent = nullptr);
  QTreeWidget* tree() const { return tree_; }
  // Adds a comment on the selection (a node, else a branch, else the document).
  void AddOnSelection(const QString& text);

 signals:
  void goTo(const QVector3D& position);
  void message(const QString& text, bool error);

 private:
  void Rebuild();
  QString SelectedId() const;
  Commander* commander_;
  QTreeWidget* tree_;
  QCheckBox* show_resolved_;
};

class PresencePanel : public QWidget {
  Q_OBJECT
 public:
  PresencePanel(DocumentModel* model, Session* session, QWidget* parent = nullptr);
  QListWidget* list() const { return list_; }

 private:
  void Rebuild();
  DocumentModel* model_;
  Session* session_;
  QListWidget* list_;
};

class MessageBar : public QFrame {
  Q_OBJECT
 public:
  explicit MessageBar(QWidget* parent = nullptr);
  void ShowError(const QString& text);
  void ShowInfo(const QString& text);
  const QString& last_error() const { return last_error_; }
  QString text() const;

 private:
  QLabel* label_;
  QTimer* hide_timer_;
  QString last_error_;
};

class ProgressPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ProgressPanel(QWidget* parent = nullptr);
  void Track(Job* job);
  int active() const { return active_; }

 private:
  QHBoxLayout* layout_;
  int active_ = 0;
};

}  // namespace skeletonlab::desktop
