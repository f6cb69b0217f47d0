#include "client/desktop/view/panels.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolButton>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <map>

#include "client/desktop/model/error_text.h"
#include "client/desktop/tools/command_parts.h"
#include "client/desktop/view/renderer.h"

namespace skeletonlab::desktop {

namespace {
QString TimeText(std::int64_t ms) {
  if (ms <= 0) return QString();
  return QDateTime::fromMSecsSinceEpoch(ms).toString(QStringLiteral("HH:mm:ss"));
}

QIcon Swatch(const QColor& c) {
  QPixmap pm(14, 14);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.setBrush(c);
  p.setPen(QPen(Qt::black, 0.8));
  p.drawEllipse(QRectF(1, 1, 12, 12));
  return QIcon(pm);
}
}  // namespace

// ---------------------------------------------------------------- history

HistoryPanel::HistoryPanel(Commander* commander, QWidget* parent)
    : QWidget(parent), commander_(commander) {
  tree_ = new QTreeWidget;
  tree_->setObjectName(QStringLiteral("history"));
  tree_->setColumnCount(5);
  tree_->setHeaderLabels({QStringLiteral("Rev"), QStringLiteral("Author"),
                          QStringLiteral("Operation"), QStringLiteral("Time"),
                          QStringLiteral("Change")});
  tree_->setRootIsDecorated(false);
  tree_->setUniformRowHeights(true);
  tree_->header()->setStretchLastSection(true);
  restore_ = new QPushButton(QStringLiteral("Restore this revision"));
  restore_->setToolTip(QStringLiteral(
      "Make the selected revision current again, as a new revision (history is kept)"));
  connect(restore_, &QPushButton::clicked, this, &HistoryPanel::RestoreSelected);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(tree_);
  layout->addWidget(restore_);
  DocumentModel* model = commander_->model();
  connect(model, &DocumentModel::reset, this, &HistoryPanel::Reload);
  connect(model, &DocumentModel::changed, this, &HistoryPanel::Append);
  // Comments (and review marks, re-read with them) are listed beside the
  // revisions: a change of comments re-reads the list.
  connect(model, &DocumentModel::commentsChanged, this, &HistoryPanel::Reload);
}

void HistoryPanel::Reload() {
  DocumentModel* model = commander_->model();
  if (model->document().isEmpty()) return;
  v1::ListRevisionsRequest req;
  req.set_document(model->document().toStdString());
  req.set_page_size(500);
  req.set_include_annotations(true);
  commander_->session()->Read<v1::ListRevisionsResponse>(
      [req](client::Client& c) { return c.ListRevisions(req); }, this,
      [this](client::Result<v1::ListRevisionsResponse> r) {
        if (!r.ok()) return;
        tree_->clear();
        newest_ = 0;
        // An undo, redo or restore names the revision it acted on (and that
        // revision's operation when the list holds it).
        std::map<std::uint64_t, std::string> ops;
        const auto annotation = [](const v1::Revision& rev) {
          return rev.kind() == "comment" || rev.kind() == "review";
        };
        for (const v1::Revision& rev : r->revisions())
          if (!annotation(rev)) ops[rev.revision()] = rev.op();
        // Newest first, as the server sends them.
        for (const v1::Revision& rev : r->revisions()) {
          QString op = QString::fromStdString(rev.op());
          // A comment or review made while this revision was current.
          if (annotation(rev)) op = QString::fromStdString(rev.kind()) + QStringLiteral(": ") + op;
          if (rev.has_of_revision()) {
            op = QStringLiteral("%1 of %2")
                     .arg(QString::fromStdString(rev.kind()))
                     .arg(rev.of_revision());
            auto it = ops.find(rev.of_revision());
            if (it != ops.end()) op += QStringLiteral(" (%1)").arg(QString::fromStdString(it->second));
          }
          auto* item = new QTreeWidgetItem(
              {QString::number(rev.revision()), QString::fromStdString(rev.author()), op,
               TimeText(rev.time_ms()), QString::fromStdString(rev.summary())});
          item->setData(0, Qt::UserRole, QVariant::fromValue<qulonglong>(rev.revision()));
          if (annotation(rev))
            for (int c = 0; c < 5; ++c) item->setForeground(c, QBrush(QColor(110, 110, 120)));
          tree_->addTopLevelItem(item);
          newest_ = std::max<std::uint64_t>(newest_, rev.revision());
        }
        for (int c = 0; c < 4; ++c) tree_->resizeColumnToContents(c);
      });
}

void HistoryPanel::Append(const ChangeInfo& info) {
  if (info.revision <= newest_) return;
  newest_ = info.revision;
  QStringList parts;
  if (info.added) parts << QStringLiteral("+%1 nodes").arg(info.added);
  if (info.removed) parts << QStringLiteral("-%1 nodes").arg(info.removed);
  if (info.changed) parts << QStringLiteral("%1 changed").arg(info.changed);
  auto* item = new QTreeWidgetItem({QString::number(info.revision), info.author, info.op,
                                    TimeText(info.time_ms), parts.join(QStringLiteral(", "))});
  item->setData(0, Qt::UserRole, QVariant::fromValue<qulonglong>(info.revision));
  tree_->insertTopLevelItem(0, item);
}

void HistoryPanel::RestoreSelected() {
  QTreeWidgetItem* item = tree_->currentItem();
  if (!item) return;
  std::uint64_t revision = item->data(0, Qt::UserRole).toULongLong();
  v1::RestoreRevisionRequest req;
  req.set_document(commander_->model()->document().toStdString());
  req.set_revision(revision);
  commander_->session()->Edit<v1::RestoreRevisionResponse>(
      [req](client::Client& c) { return c.RestoreRevision(req); }, this,
      [this, revision](client::Result<v1::RestoreRevisionResponse> r) {
        if (!r.ok())
          emit commander_->error(ReadableError(r.error(), QStringLiteral("Restore")),
                                 r.error().nodes);
        else
          emit commander_->info(QStringLiteral("Restored revision %1 as revision %2")
                                    .arg(revision)
                                    .arg(r->revision()));
      });
}

// ---------------------------------------------------------------- comments

namespace {
// A comment whose anchor is gone: a red ring with a slash.
QIcon OrphanMarker() {
  QPixmap pm(14, 14);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(QPen(QColor(200, 40, 40), 1.8));
  p.setBrush(QColor(255, 235, 235));
  p.drawEllipse(QRectF(1.5, 1.5, 11, 11));
  p.drawLine(QPointF(3.5, 10.5), QPointF(10.5, 3.5));
  return QIcon(pm);
}

QString DateTimeText(std::int64_t ms) {
  if (ms <= 0) return QString();
  QDateTime t = QDateTime::fromMSecsSinceEpoch(ms);
  return t.date() == QDate::currentDate() ? t.toString(QStringLiteral("HH:mm"))
                                          : t.toString(QStringLiteral("yyyy-MM-dd HH:mm"));
}

bool HasBranch(const v1::Comment& c) {
  return c.has_branch() && (c.branch().a() != 0 || c.branch().b() != 0);
}
}  // namespace

QString CommentsPanel::OrphanText(const v1::Comment& c) {
  if (!c.orphaned()) return QString();
  return HasBranch(c) && !c.has_node() ? QStringLiteral("orphaned: its branch is gone")
                                       : QStringLiteral("orphaned: its node is gone");
}

QString CommentsPanel::ResolvedText(const v1::Comment& c) {
  if (!c.resolved()) return QString();
  QString text =
      c.resolved_by().empty()
          ? QStringLiteral("resolved")
          : QStringLiteral("resolved by %1").arg(QString::fromStdString(c.resolved_by()));
  QString when = DateTimeText(c.resolved_time_ms());
  if (!when.isEmpty())
    text +=
        (when.contains(QLatin1Char('-')) ? QStringLiteral(" on ") : QStringLiteral(" at ")) + when;
  return text;
}

QString CommentsPanel::StateText(const QTreeWidgetItem* item) {
  return item ? item->data(kText, Qt::UserRole).toString() : QString();
}

CommentsPanel::CommentsPanel(Commander* commander, QWidget* parent)
    : QWidget(parent), commander_(commander) {
  tree_ = new QTreeWidget;
  tree_->setObjectName(QStringLiteral("comments"));
  tree_->setColumnCount(4);
  tree_->setHeaderLabels({QStringLiteral("#"), QStringLiteral("On"), QStringLiteral("Author"),
                          QStringLiteral("Comment")});
  tree_->setRootIsDecorated(true);
  tree_->setWordWrap(false);
  tree_->header()->setStretchLastSection(true);
  // Filters: author (the server's ListComments filter), state and anchor.
  author_ = new QComboBox;
  author_->setObjectName(QStringLiteral("comments.author"));
  author_->setEditable(true);
  author_->setInsertPolicy(QComboBox::NoInsert);
  author_->addItem(QString());
  author_->lineEdit()->setPlaceholderText(QStringLiteral("any author"));
  author_->setToolTip(QStringLiteral("Only this author's comments (empty: everyone's)"));
  state_ = new QComboBox;
  state_->setObjectName(QStringLiteral("comments.state"));
  state_->addItems({QStringLiteral("Open"), QStringLiteral("Resolved"), QStringLiteral("All")});
  state_->setToolTip(QStringLiteral("Open threads, resolved threads, or both"));
  anchor_ = new QComboBox;
  anchor_->setObjectName(QStringLiteral("comments.anchor"));
  anchor_->addItems({QStringLiteral("Any anchor"), QStringLiteral("On nodes"),
                     QStringLiteral("On branches"), QStringLiteral("On the document"),
                     QStringLiteral("Orphaned")});
  anchor_->setToolTip(
      QStringLiteral("What the comments are on; orphaned: their node or branch is gone"));
  auto* filters = new QHBoxLayout;
  filters->addWidget(author_, 2);
  filters->addWidget(state_, 1);
  filters->addWidget(anchor_, 1);
  auto* add = new QPushButton(QStringLiteral("Add"));
  add->setToolTip(QStringLiteral("Comment on the selected node or branch, or on the document"));
  auto* reply = new QPushButton(QStringLiteral("Reply"));
  reply->setObjectName(QStringLiteral("comments.reply"));
  reply->setToolTip(QStringLiteral("Reply to the chosen comment's thread"));
  auto* edit = new QPushButton(QStringLiteral("Edit"));
  auto* resolve = new QPushButton(QStringLiteral("Resolve"));
  resolve->setToolTip(QStringLiteral("Resolve the comment, or reopen a resolved one"));
  auto* remove = new QPushButton(QStringLiteral("Delete"));
  auto* buttons = new QHBoxLayout;
  for (QWidget* w :
       {static_cast<QWidget*>(add), static_cast<QWidget*>(reply), static_cast<QWidget*>(edit),
        static_cast<QWidget*>(resolve), static_cast<QWidget*>(remove)})
    buttons->addWidget(w);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(filters);
  layout->addWidget(tree_);
  layout->addLayout(buttons);

  throttle_ = new QTimer(this);
  throttle_->setSingleShot(true);
  throttle_->setInterval(300);
  connect(throttle_, &QTimer::timeout, this, [this] {
    if (pending_ && !in_flight_) {
      pending_ = false;
      Read();
    }
  });
  DocumentModel* model = commander_->model();
  // The feed says when a comment changed; an edit may orphan a comment or
  // anchor it again (no comment event for that): read after edits too.
  connect(model, &DocumentModel::commentsChanged, this, &CommentsPanel::Reload);
  connect(model, &DocumentModel::reset, this, &CommentsPanel::Reload);
  connect(model, &DocumentModel::changed, this, &CommentsPanel::Reload);
  connect(author_, &QComboBox::currentTextChanged, this, &CommentsPanel::Reload);
  connect(state_, qOverload<int>(&QComboBox::currentIndexChanged), this, &CommentsPanel::Reload);
  connect(anchor_, qOverload<int>(&QComboBox::currentIndexChanged), this, &CommentsPanel::Rebuild);
  connect(add, &QPushButton::clicked, this, [this] {
    bool ok = false;
    QString text = QInputDialog::getMultiLineText(this, QStringLiteral("Add comment"),
                                                  QStringLiteral("Comment:"), QString(), &ok);
    if (ok && !text.trimmed().isEmpty()) AddOnSelection(text.trimmed());
  });
  connect(reply, &QPushButton::clicked, this, [this] {
    QString id = SelectedId();
    if (id.isEmpty()) {
      emit message(QStringLiteral("Reply needs a comment: choose one in the list first."), true);
      return;
    }
    bool ok = false;
    QString text = QInputDialog::getMultiLineText(this, QStringLiteral("Reply"),
                                                  QStringLiteral("Reply:"), QString(), &ok);
    if (ok && !text.trimmed().isEmpty()) Reply(id, text.trimmed());
  });
  auto call = [this](const QString& label,
                     std::function<client::Result<v1::Comment>(client::Client&)> f) {
    commander_->session()->Edit<v1::Comment>(
        std::move(f), this, [this, label](client::Result<v1::Comment> r) {
          if (!r.ok()) emit message(ReadableError(r.error(), label), true);
        });
  };
  auto listed = [this](const QString& id) -> const v1::Comment* {
    for (const v1::Comment& c : listed_)
      if (QString::fromStdString(c.id()) == id) return &c;
    return nullptr;
  };
  connect(edit, &QPushButton::clicked, this, [this, call, listed] {
    QString id = SelectedId();
    const v1::Comment* c = listed(id);
    if (!c) return;
    bool ok = false;
    QString text = QInputDialog::getMultiLineText(this, QStringLiteral("Edit comment"),
                                                  QStringLiteral("Comment:"),
                                                  QString::fromStdString(c->text()), &ok);
    if (!ok) return;
    v1::EditCommentRequest req;
    req.set_document(commander_->model()->document().toStdString());
    req.set_comment(id.toStdString());
    req.set_text(text.trimmed().toStdString());
    call(QStringLiteral("Editing the comment"),
         [req](client::Client& c) { return c.EditComment(req); });
  });
  connect(resolve, &QPushButton::clicked, this, [this, call, listed] {
    QString id = SelectedId();
    const v1::Comment* c = listed(id);
    if (!c) return;
    v1::ResolveCommentRequest req;
    req.set_document(commander_->model()->document().toStdString());
    req.set_comment(id.toStdString());
    req.set_resolved(!c->resolved());
    call(c->resolved() ? QStringLiteral("Reopening the comment")
                       : QStringLiteral("Resolving the comment"),
         [req](client::Client& c) { return c.ResolveComment(req); });
  });
  connect(remove, &QPushButton::clicked, this, [this] {
    QString id = SelectedId();
    if (id.isEmpty()) return;
    v1::DeleteCommentRequest req;
    req.set_document(commander_->model()->document().toStdString());
    req.set_comment(id.toStdString());
    commander_->session()->Edit<bool>(
        [req](client::Client& c) -> client::Result<bool> {
          auto r = c.DeleteComment(req);
          if (!r.ok()) return r.error();
          return true;
        },
        this,
        [this](client::Result<bool> r) {
          if (!r.ok())
            emit message(ReadableError(r.error(), QStringLiteral("Deleting the comment")), true);
        });
  });
  connect(tree_, &QTreeWidget::itemDoubleClicked, this, [this, listed](QTreeWidgetItem* item) {
    const v1::Comment* c = listed(item->data(kNumber, Qt::UserRole).toString());
    if (!c) return;
    const DocumentMirror& m = commander_->model()->mirror();
    QVector3D pos(c->position().x(), c->position().y(), c->position().z());
    if (c->has_node() && m.Has(c->node())) {
      const NodeRecord& r = m.Node(c->node());
      pos = QVector3D(r.x, r.y, r.z);
      commander_->SelectNodes({c->node()}, v1::SetSelectionRequest::REPLACE);
    } else if (HasBranch(*c) && !c->orphaned() && m.Linked(c->branch().a(), c->branch().b())) {
      commander_->SelectBranches({{c->branch().a(), c->branch().b()}},
                                 v1::SetSelectionRequest::REPLACE);
    }
    emit goTo(pos);
  });
}

CommentsPanel::StateFilter CommentsPanel::state() const {
  return static_cast<StateFilter>(std::max(0, state_->currentIndex()));
}

CommentsPanel::AnchorFilter CommentsPanel::anchor() const {
  return static_cast<AnchorFilter>(std::max(0, anchor_->currentIndex()));
}

void CommentsPanel::SetFilter(const QString& author, StateFilter state, AnchorFilter anchor) {
  QSignalBlocker a(author_), s(state_), n(anchor_);
  author_->setEditText(author);
  state_->setCurrentIndex(int(state));
  anchor_->setCurrentIndex(int(anchor));
  Reload();
}

QString CommentsPanel::SelectedId() const {
  QTreeWidgetItem* item = tree_->currentItem();
  return item ? item->data(kNumber, Qt::UserRole).toString() : QString();
}

QTreeWidgetItem* CommentsPanel::Item(const QString& id) const {
  for (QTreeWidgetItemIterator it(tree_); *it; ++it)
    if ((*it)->data(kNumber, Qt::UserRole).toString() == id) return *it;
  return nullptr;
}

void CommentsPanel::AddOnSelection(const QString& text) {
  DocumentModel* model = commander_->model();
  v1::AddCommentRequest req;
  req.set_document(model->document().toStdString());
  req.set_text(text.toStdString());
  const SelectionSet& sel = model->selection();
  if (sel.nodes.size() == 1) {
    req.set_node(*sel.nodes.begin());
  } else if (sel.nodes.empty() && sel.branches.size() == 1) {
    *req.mutable_branch() = ToLink(sel.branches.front());
  }
  commander_->session()->Edit<v1::Comment>(
      [req](client::Client& c) { return c.AddComment(req); }, this,
      [this](client::Result<v1::Comment> r) {
        if (!r.ok())
          emit message(ReadableError(r.error(), QStringLiteral("Adding the comment")), true);
      });
}

void CommentsPanel::Reply(const QString& comment, const QString& text) {
  v1::AddCommentRequest req;
  req.set_document(commander_->model()->document().toStdString());
  req.set_text(text.toStdString());
  req.set_reply_to(comment.toStdString());
  commander_->session()->Edit<v1::Comment>(
      [req](client::Client& c) { return c.AddComment(req); }, this,
      [this](client::Result<v1::Comment> r) {
        if (!r.ok()) emit message(ReadableError(r.error(), QStringLiteral("Replying")), true);
      });
}

void CommentsPanel::Reload() {
  if (commander_->model()->document().isEmpty()) return;
  if (in_flight_ || throttle_->isActive()) {
    pending_ = true;
    return;
  }
  Read();
}

void CommentsPanel::Read() {
  const std::string document = commander_->model()->document().toStdString();
  v1::ListCommentsRequest req;
  req.set_document(document);
  // The server filters by author and leaves resolved comments out for
  // "Open"; threads and anchors are sorted out here.
  req.set_include_resolved(state() != StateFilter::kOpen);
  req.set_author(author_->currentText().trimmed().toStdString());
  in_flight_ = true;
  commander_->session()->Read<v1::ListCommentsResponse>(
      [req](client::Client& c) { return c.ListComments(req); }, this,
      [this, document](client::Result<v1::ListCommentsResponse> r) {
        in_flight_ = false;
        ++reads_;
        throttle_->start();
        if (document != commander_->model()->document().toStdString()) return;
        if (!r.ok()) {
          emit message(ReadableError(r.error(), QStringLiteral("Reading the comments")), true);
          return;
        }
        listed_.assign(r->comments().begin(), r->comments().end());
        Rebuild();
      });
}

void CommentsPanel::Rebuild() {
  const QString current = SelectedId();
  const auto& all = commander_->model()->comments();
  // The numbers of the view's markers (every comment, by id).
  std::map<std::string, int> numbers;
  int index = 0;
  for (const auto& [id, c] : all) numbers[id] = ++index;
  auto number = [&](const std::string& id) {
    auto it = numbers.find(id);
    return it == numbers.end() ? QString() : QString::number(it->second);
  };
  // A thread's state is its first comment's (the model knows every comment,
  // also those the list leaves out).
  auto thread_resolved = [&](const v1::Comment& c) {
    if (c.reply_to().empty()) return c.resolved();
    for (const v1::Comment& o : listed_)
      if (o.id() == c.reply_to()) return o.resolved();
    auto it = all.find(c.reply_to());
    return it != all.end() && it->second.resolved;
  };
  const StateFilter st = state();
  const AnchorFilter an = anchor();
  auto shown = [&](const v1::Comment& c) {
    if (st == StateFilter::kResolved && !thread_resolved(c)) return false;
    if (st == StateFilter::kOpen && thread_resolved(c)) return false;
    switch (an) {
      case AnchorFilter::kNode:
        return c.has_node();
      case AnchorFilter::kBranch:
        return !c.has_node() && HasBranch(c);
      case AnchorFilter::kDocument:
        return !c.has_node() && !HasBranch(c);
      case AnchorFilter::kOrphaned:
        return c.orphaned();
      default:
        return true;
    }
  };
  tree_->clear();
  std::map<std::string, QTreeWidgetItem*> threads;
  QStringList authors;
  for (const v1::Comment& c : listed_) {
    const QString author = QString::fromStdString(c.author());
    if (!authors.contains(author)) authors << author;
    if (!shown(c)) continue;
    QString on = c.has_node() ? QStringLiteral("node %1").arg(c.node())
                 : HasBranch(c)
                     ? QStringLiteral("branch %1-%2").arg(c.branch().a()).arg(c.branch().b())
                     : QStringLiteral("document");
    if (c.orphaned()) on += QStringLiteral(" (gone)");
    // What is said of its state, under its text: orphaned (a thread's
    // first comment says it for the thread), who resolved it and when.
    QStringList state;
    if (c.reply_to().empty() || !threads.count(c.reply_to())) {
      if (!OrphanText(c).isEmpty()) state << OrphanText(c);
    }
    if (!ResolvedText(c).isEmpty()) state << ResolvedText(c);
    const QString state_text = state.join(QStringLiteral("; "));
    QString text = QString::fromStdString(c.text());
    if (!state_text.isEmpty()) text += QStringLiteral("\n") + state_text;
    auto* item = new QTreeWidgetItem({number(c.id()), on, author, text});
    item->setData(kNumber, Qt::UserRole, QString::fromStdString(c.id()));
    item->setData(kText, Qt::UserRole, state_text.isEmpty() ? QStringLiteral("open") : state_text);
    QString tip = text;
    if (!c.reply_to().empty())
      tip += QStringLiteral("\n(a reply to %1)").arg(QString::fromStdString(c.reply_to()));
    item->setToolTip(kText, tip);
    if (c.orphaned()) {
      item->setIcon(kOn, OrphanMarker());
      item->setToolTip(
          kOn, OrphanText(c) + QStringLiteral(": the comment keeps its last position (an undo "
                                              "that brings it back anchors it again)"));
      item->setForeground(kOn, QColor(180, 30, 30));
    }
    if (c.resolved())
      for (int col : {int(kText), int(kAuthor), int(kOn)})
        item->setForeground(col, QColor(125, 125, 125));
    auto parent = c.reply_to().empty() ? threads.end() : threads.find(c.reply_to());
    if (parent != threads.end()) {
      parent->second->addChild(item);
      parent->second->setExpanded(true);
    } else {
      if (!c.reply_to().empty()) {
        // Its thread's first comment is not listed (another author's).
        QString root = number(c.reply_to());
        item->setText(kOn, root.isEmpty() ? on + QStringLiteral(", a reply")
                                          : on + QStringLiteral(", reply to #%1").arg(root));
      }
      tree_->addTopLevelItem(item);
      if (c.reply_to().empty()) threads[c.id()] = item;
    }
    if (QString::fromStdString(c.id()) == current) tree_->setCurrentItem(item);
  }
  // The authors seen, to pick from (the typed text stays).
  const QString typed = author_->currentText();
  {
    QSignalBlocker block(author_);
    for (const QString& a : authors)
      if (author_->findText(a) < 0) author_->addItem(a);
    author_->setEditText(typed);
  }
  for (int c = 0; c < kText; ++c) tree_->resizeColumnToContents(c);
}

// ---------------------------------------------------------------- presence

PresencePanel::PresencePanel(DocumentModel* model, Session* session, QWidget* parent)
    : QWidget(parent), model_(model), session_(session) {
  list_ = new QListWidget;
  list_->setObjectName(QStringLiteral("presence"));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(list_);
  connect(model_, &DocumentModel::presenceChanged, this, &PresencePanel::Rebuild);
  connect(model_, &DocumentModel::selectionChanged, this, &PresencePanel::Rebuild);
}

void PresencePanel::Rebuild() {
  list_->clear();
  for (const client::PresenceInfo& p : model_->presence()) {
    bool me = QString::fromStdString(p.user) == session_->user();
    std::size_t nodes = me ? model_->selection().nodes.size() : p.selected_nodes.size();
    std::size_t branches = me ? model_->selection().branches.size() : p.selected_branches.size();
    QString text = QString::fromStdString(p.user);
    if (me) text += QStringLiteral(" (you)");
    if (p.sessions > 1) text += QStringLiteral(", %1 windows").arg(p.sessions);
    if (nodes || branches)
      text += QStringLiteral(": %1 %2, %3 %4 selected")
                  .arg(nodes)
                  .arg(nodes == 1 ? QStringLiteral("node") : QStringLiteral("nodes"))
                  .arg(branches)
                  .arg(branches == 1 ? QStringLiteral("branch") : QStringLiteral("branches"));
    QColor c(QString::fromStdString(p.color));
    auto* item = new QListWidgetItem(Swatch(c.isValid() ? c : QColor(Qt::gray)), text);
    list_->addItem(item);
  }
}

// ---------------------------------------------------------------- annotations

namespace {
// Row kinds (UserRole) and their keys (UserRole + 1).
enum AnnotationRow { kTypeRow = 1, kTagRow = 2, kLockedRow = 3 };

QIcon TypeSwatch(std::uint32_t type) { return Swatch(TypeColor(type)); }

QIcon LockSwatch() {
  QPixmap pm(14, 14);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setBrush(QColor(26, 26, 33));
  p.setPen(Qt::NoPen);
  p.drawRect(QRectF(1, 1, 12, 12));
  p.setBrush(QColor(150, 150, 150));
  p.drawRect(QRectF(4, 4, 6, 6));
  return QIcon(pm);
}

QString Capitalized(QString s) {
  if (!s.isEmpty()) s[0] = s[0].toUpper();
  return s;
}
}  // namespace

AnnotationsPanel::AnnotationsPanel(Commander* commander, QWidget* parent)
    : QWidget(parent), commander_(commander) {
  selection_ = new QLabel;
  selection_->setObjectName(QStringLiteral("annotations.selection"));
  selection_->setWordWrap(true);
  selection_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  tree_ = new QTreeWidget;
  tree_->setObjectName(QStringLiteral("annotations"));
  tree_->setColumnCount(2);
  tree_->setHeaderLabels({QStringLiteral("Annotation"), QStringLiteral("Nodes")});
  tree_->setUniformRowHeights(true);
  tree_->setToolTip(QStringLiteral("Click to select the nodes; Shift+click adds them"));
  tree_->header()->setStretchLastSection(false);
  tree_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  tree_->header()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(selection_);
  layout->addWidget(tree_, 1);
  DocumentModel* model = commander_->model();
  connect(model, &DocumentModel::reset, this, [this] {
    built_ = false;
    Rebuild();
    UpdateSelection();
  });
  connect(model, &DocumentModel::changed, this, [this] {
    Rebuild();
    UpdateSelection();
  });
  connect(model, &DocumentModel::selectionChanged, this, &AnnotationsPanel::UpdateSelection);
  connect(tree_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item) {
    Activate(item, QApplication::keyboardModifiers() & Qt::ShiftModifier);
  });
  Rebuild();
  UpdateSelection();
}

void AnnotationsPanel::Rebuild() {
  const DocumentMirror& m = commander_->model()->mirror();
  if (built_ && m.type_counts() == shown_types_ && m.tag_counts() == shown_tags_ &&
      m.locked_count() == shown_locked_)
    return;
  built_ = true;
  shown_types_ = m.type_counts();
  shown_tags_ = m.tag_counts();
  shown_locked_ = m.locked_count();
  tree_->clear();
  auto group = [&](const QString& title) {
    auto* g = new QTreeWidgetItem({title, QString()});
    QFont f = g->font(0);
    f.setBold(true);
    g->setFont(0, f);
    g->setFlags(Qt::ItemIsEnabled);
    tree_->addTopLevelItem(g);
    g->setExpanded(true);
    return g;
  };
  auto count = [](std::uint64_t n) { return QString::number(n); };
  tags_ = group(shown_tags_.empty() ? QStringLiteral("Tags (none)") : QStringLiteral("Tags"));
  for (const auto& [tag, n] : shown_tags_) {
    auto* item = new QTreeWidgetItem(tags_, {QString::fromStdString(tag), count(n)});
    item->setData(0, Qt::UserRole, int(kTagRow));
    item->setData(0, Qt::UserRole + 1, QString::fromStdString(tag));
    item->setTextAlignment(1, Qt::AlignRight | Qt::AlignVCenter);
    item->setToolTip(0, QStringLiteral("Click: select the %1 tagged \"%2\"")
                            .arg(Counted(n, "node", "nodes"))
                            .arg(QString::fromStdString(tag)));
  }
  tags_->setExpanded(true);
  types_ = group(QStringLiteral("Types"));
  for (const auto& [type, n] : shown_types_) {
    QString name = Capitalized(QString::fromStdString(TypeName(type)));
    if (type < 7) name += QStringLiteral(" (%1)").arg(type);
    auto* item = new QTreeWidgetItem(types_, {name, count(n)});
    item->setIcon(0, TypeSwatch(type));
    item->setData(0, Qt::UserRole, int(kTypeRow));
    item->setData(0, Qt::UserRole + 1, QVariant::fromValue<qulonglong>(type));
    item->setTextAlignment(1, Qt::AlignRight | Qt::AlignVCenter);
    item->setToolTip(0, QStringLiteral("Click: select the %1 of this type").arg(Counted(n, "node", "nodes")));
  }
  types_->setExpanded(true);
  locked_ = nullptr;
  if (shown_locked_ > 0) {
    locked_ = new QTreeWidgetItem({QStringLiteral("Locked"), count(shown_locked_)});
    locked_->setIcon(0, LockSwatch());
    locked_->setData(0, Qt::UserRole, int(kLockedRow));
    locked_->setTextAlignment(1, Qt::AlignRight | Qt::AlignVCenter);
    locked_->setToolTip(0, QStringLiteral("Click: select the locked nodes"));
    tree_->addTopLevelItem(locked_);
  }
}

QTreeWidgetItem* AnnotationsPanel::TagItem(const QString& tag) const {
  if (!tags_) return nullptr;
  for (int i = 0; i < tags_->childCount(); ++i)
    if (tags_->child(i)->data(0, Qt::UserRole + 1).toString() == tag) return tags_->child(i);
  return nullptr;
}

QTreeWidgetItem* AnnotationsPanel::TypeItem(std::uint32_t type) const {
  if (!types_) return nullptr;
  for (int i = 0; i < types_->childCount(); ++i)
    if (types_->child(i)->data(0, Qt::UserRole + 1).toULongLong() == type) return types_->child(i);
  return nullptr;
}

void AnnotationsPanel::Activate(QTreeWidgetItem* item, bool add) {
  if (!item) return;
  const int row = item->data(0, Qt::UserRole).toInt();
  v1::SetSelectionRequest req;
  req.set_mode(add ? v1::SetSelectionRequest::ADD : v1::SetSelectionRequest::REPLACE);
  switch (row) {
    case kTagRow:
      req.set_tag(item->data(0, Qt::UserRole + 1).toString().toStdString());
      break;
    case kTypeRow:
      req.set_type(std::uint32_t(item->data(0, Qt::UserRole + 1).toULongLong()));
      break;
    case kLockedRow:
      commander_->SelectNodes(commander_->model()->mirror().LockedNodes(), req.mode());
      return;
    default:
      return;
  }
  commander_->Select(std::move(req));
}

QString AnnotationsPanel::SelectionText(const DocumentModel& model) {
  const DocumentMirror& m = model.mirror();
  const SelectionSet& sel = model.selection();
  if (sel.nodes.empty()) return QString();
  auto tag_list = [](const std::vector<std::string>& tags) {
    QStringList out;
    for (const std::string& t : tags) out << QString::fromStdString(t);
    return out.join(QStringLiteral(", "));
  };
  if (sel.nodes.size() == 1) {
    std::uint64_t id = *sel.nodes.begin();
    if (!m.Has(id)) return QStringLiteral("node %1").arg(id);
    QString text =
        QStringLiteral("node %1: %2").arg(id).arg(QString::fromStdString(TypeName(m.Type(id))));
    if (m.Type(id) >= 7) text += QStringLiteral(" (custom)");
    text += m.Locked(id) ? QStringLiteral(", locked") : QStringLiteral(", not locked");
    const auto& tags = m.Tags(id);
    text +=
        tags.empty() ? QStringLiteral(", no tags") : QStringLiteral(", tags: ") + tag_list(tags);
    return text;
  }
  // A huge selection is only counted (this runs on every change).
  if (sel.nodes.size() > 20000) return QStringLiteral("%1 nodes").arg(sel.nodes.size());
  std::size_t locked = 0;
  std::map<std::uint32_t, std::size_t> types;
  std::map<std::string, std::size_t> tags;
  for (std::uint64_t id : sel.nodes) {
    if (!m.Has(id)) continue;
    locked += m.Locked(id) ? 1 : 0;
    ++types[m.Type(id)];
    for (const std::string& t : m.Tags(id)) ++tags[t];
  }
  QStringList type_parts;
  for (const auto& [type, n] : types)
    type_parts << QStringLiteral("%1 %2").arg(n).arg(QString::fromStdString(TypeName(type)));
  QString text = QStringLiteral("%1 nodes: %2")
                     .arg(sel.nodes.size())
                     .arg(type_parts.join(QStringLiteral(", ")));
  text += locked ? QStringLiteral("; %1 locked").arg(locked) : QStringLiteral("; none locked");
  if (!tags.empty()) {
    QStringList tag_parts;
    for (const auto& [tag, n] : tags)
      tag_parts << (n == sel.nodes.size()
                        ? QString::fromStdString(tag)
                        : QStringLiteral("%1 (%2)").arg(QString::fromStdString(tag)).arg(n));
    text += QStringLiteral("; tags: ") + tag_parts.join(QStringLiteral(", "));
  }
  return text;
}

void AnnotationsPanel::UpdateSelection() {
  QString text = SelectionText(*commander_->model());
  selection_->setText(text.isEmpty() ? QStringLiteral("Selected: nothing")
                                     : QStringLiteral("Selected %1").arg(text));
}

// ---------------------------------------------------------------- message bar

MessageBar::MessageBar(QWidget* parent) : QFrame(parent) {
  setObjectName(QStringLiteral("messageBar"));
  label_ = new QLabel;
  label_->setWordWrap(true);
  label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* close = new QToolButton;
  close->setText(QStringLiteral("x"));
  close->setAutoRaise(true);
  connect(close, &QToolButton::clicked, this, &QWidget::hide);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(8, 4, 4, 4);
  layout->addWidget(label_, 1);
  layout->addWidget(close);
  hide_timer_ = new QTimer(this);
  hide_timer_->setSingleShot(true);
  connect(hide_timer_, &QTimer::timeout, this, &QWidget::hide);
  hide();
}

void MessageBar::ShowError(const QString& text) {
  last_error_ = text;
  setStyleSheet(QStringLiteral("#messageBar { background: #fde2e1; border: 1px solid #e0a09c; }"));
  label_->setText(text);
  hide_timer_->stop();
  show();
}

void MessageBar::ShowInfo(const QString& text) {
  setStyleSheet(QStringLiteral("#messageBar { background: #e6f0fb; border: 1px solid #a9c4e6; }"));
  label_->setText(text);
  show();
  hide_timer_->start(5000);
}

QString MessageBar::text() const { return label_->text(); }

// ---------------------------------------------------------------- progress

ProgressPanel::ProgressPanel(QWidget* parent) : QWidget(parent) {
  layout_ = new QHBoxLayout(this);
  layout_->setContentsMargins(0, 0, 0, 0);
}

void ProgressPanel::Track(Job* job) {
  auto* box = new QWidget;
  auto* row = new QHBoxLayout(box);
  row->setContentsMargins(0, 0, 0, 0);
  auto* label = new QLabel(job->title());
  auto* bar = new QProgressBar;
  bar->setRange(0, 0);  // busy until the first fraction
  bar->setMaximumWidth(160);
  bar->setMaximumHeight(16);
  auto* cancel = new QToolButton;
  cancel->setText(QStringLiteral("Cancel"));
  cancel->setToolTip(QStringLiteral("Cancel: the server commits nothing"));
  row->addWidget(label);
  row->addWidget(bar);
  row->addWidget(cancel);
  layout_->addWidget(box);
  ++active_;
  connect(cancel, &QToolButton::clicked, job, &Job::cancel);
  connect(cancel, &QToolButton::clicked, cancel, [cancel] { cancel->setEnabled(false); });
  connect(job, &Job::progress, bar, [bar, label, job](double f, const QString& stage) {
    // A known fraction moves the bar; an unknown one (-1: a stage that cannot
    // tell how far it is) makes it a busy indicator again.
    if (f >= 0) {
      bar->setRange(0, 1000);
      bar->setValue(int(std::lround(std::min(f, 1.0) * 1000)));
    } else {
      bar->setRange(0, 0);
    }
    if (!stage.isEmpty()) label->setText(QStringLiteral("%1: %2").arg(job->title(), stage));
  });
  connect(job, &Job::done, box, [this, box] {
    --active_;
    box->deleteLater();
  });
}

}  // namespace skeletonlab::desktop
