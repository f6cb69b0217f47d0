// Docked panels and bars around the viewport:
//   HistoryPanel   every revision (number, author, operation, time, summary),
//                  newest first, kept current by the change feed; Restore
//                  makes the chosen revision current as a new one
//   CommentsPanel  review comments as threads (replies under their thread's
//                  first comment), read from the server (ListComments) with
//                  filters by author, state (open, resolved, all) and anchor
//                  (node, branch, document, orphaned); anchor, author, text,
//                  state (who resolved it and when; an orphaned comment says
//                  its node or branch is gone, with a marker); add on the
//                  selection, reply, edit, resolve or reopen, delete;
//                  double-click goes to the anchor
//   PresencePanel  who has the document open, in their colour, and what they
//                  have selected
//   AnnotationsPanel  the selected node's type, lock and tags; the document's
//                  tags, types and locked nodes with their counts; a click
//                  on one selects its nodes (Shift+click adds them)
//   MessageBar     the last refusal or notice, readable, above the view
//   ProgressPanel  long operations with a progress bar and Cancel, in the
//                  status bar: the bar follows the job's fraction, and is a
//                  busy indicator while the fraction is unknown (-1)
#pragma once

#include <QFrame>
#include <QWidget>
#include <map>
#include <string>
#include <vector>

#include "client/desktop/model/document_model.h"
#include "client/desktop/tools/commander.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTreeWidget;
class QTreeWidgetItem;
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
  // Which comments the panel lists: by thread state, and by anchor.
  enum class StateFilter { kOpen = 0, kResolved = 1, kAll = 2 };
  enum class AnchorFilter { kAny = 0, kNode = 1, kBranch = 2, kDocument = 3, kOrphaned = 4 };
  // Columns. The comment's cell says its state under its text (orphaned, who
  // resolved it and when); StateText() reads it from a row.
  enum Column { kNumber = 0, kOn = 1, kAuthor = 2, kText = 3 };

  CommentsPanel(Commander* commander, QWidget* parent = nullptr);
  QTreeWidget* tree() const { return tree_; }
  // Adds a comment on the selection (a node, else a branch, else the document).
  void AddOnSelection(const QString& text);
  // Replies to a comment (the reply joins its thread: AddCommentRequest.reply_to).
  void Reply(const QString& comment, const QString& text);
  // Reads the comments again (at most one read in flight, one after it).
  void Reload();
  // The filters: `author` empty for everyone.
  void SetFilter(const QString& author, StateFilter state, AnchorFilter anchor);
  QComboBox* author_filter() const { return author_; }
  QComboBox* state_filter() const { return state_; }
  QComboBox* anchor_filter() const { return anchor_; }
  // The row of a comment (a reply's is a child of its thread's first
  // comment); nullptr when it is not listed.
  QTreeWidgetItem* Item(const QString& id) const;
  // Answers read so far (for tests).
  int reads() const { return reads_; }
  // A row's state as shown: "open", "orphaned: its node is gone", "resolved
  // by alice at 15:46", or both of the last joined by "; ".
  static QString StateText(const QTreeWidgetItem* item);
  // "orphaned: its node is gone" / "orphaned: its branch is gone"; empty for
  // a comment that is not orphaned.
  static QString OrphanText(const v1::Comment& c);
  // "resolved by alice at 15:46" (a date for another day); empty while open.
  static QString ResolvedText(const v1::Comment& c);

 signals:
  void goTo(const QVector3D& position);
  void message(const QString& text, bool error);

 private:
  void Read();
  void Rebuild();
  QString SelectedId() const;
  StateFilter state() const;
  AnchorFilter anchor() const;
  Commander* commander_;
  QTreeWidget* tree_;
  QComboBox *author_, *state_, *anchor_;
  // The last answer, as the server ordered it (by creation).
  std::vector<v1::Comment> listed_;
  QTimer* throttle_;
  bool in_flight_ = false, pending_ = false;
  int reads_ = 0;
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

class AnnotationsPanel : public QWidget {
  Q_OBJECT
 public:
  AnnotationsPanel(Commander* commander, QWidget* parent = nullptr);
  QTreeWidget* tree() const { return tree_; }
  QLabel* selection_label() const { return selection_; }
  // The row of a tag or a type (nullptr when there is none).
  QTreeWidgetItem* TagItem(const QString& tag) const;
  QTreeWidgetItem* TypeItem(std::uint32_t type) const;
  // What a click on a row does: selects its nodes (`add`: adds them).
  void Activate(QTreeWidgetItem* item, bool add);
  // "node 12: soma, locked, tags: a, b" for one selected node; a summary for
  // several; empty for none.
  static QString SelectionText(const DocumentModel& model);

 private:
  void Rebuild();
  void UpdateSelection();
  Commander* commander_;
  QLabel* selection_;
  QTreeWidget* tree_;
  QTreeWidgetItem *types_ = nullptr, *tags_ = nullptr, *locked_ = nullptr;
  // What the rows show, to rebuild only when a count changed.
  std::map<std::uint32_t, std::uint64_t> shown_types_;
  std::map<std::string, std::uint64_t> shown_tags_;
  std::uint64_t shown_locked_ = 0;
  bool built_ = false;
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
