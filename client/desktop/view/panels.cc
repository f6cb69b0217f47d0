#include "client/desktop/view/panels.h"

#include <QCheckBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <map>

#include "client/desktop/model/error_text.h"
#include "client/desktop/tools/command_parts.h"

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
}

void HistoryPanel::Reload() {
  DocumentModel* model = commander_->model();
  if (model->document().isEmpty()) return;
  v1::ListRevisionsRequest req;
  req.set_document(model->document().toStdString());
  req.set_page_size(500);
  commander_->session()->Read<v1::ListRevisionsResponse>(
      [req](client::Client& c) { return c.ListRevisions(req); }, this,
      [this](client::Result<v1::ListRevisionsResponse> r) {
        if (!r.ok()) return;
        tree_->clear();
        newest_ = 0;
        // An undo, redo or restore names the revision it acted on (and that
        // revision's operation when the list holds it).
        std::map<std::uint64_t, std::string> ops;
        for (const v1::Revision& rev : r->revisions()) ops[rev.revision()] = rev.op();
        // Newest first, as the server sends them.
        for (const v1::Revision& rev : r->revisions()) {
          QString op = QString::fromStdString(rev.op());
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

CommentsPanel::CommentsPanel(Commander* commander, QWidget* parent)
    : QWidget(parent), commander_(commander) {
  tree_ = new QTreeWidget;
  tree_->setObjectName(QStringLiteral("comments"));
  tree_->setColumnCount(4);
  tree_->setHeaderLabels({QStringLiteral("#"), QStringLiteral("On"), QStringLiteral("Author"),
                          QStringLiteral("Comment")});
  tree_->setRootIsDecorated(false);
  tree_->header()->setStretchLastSection(true);
  show_resolved_ = new QCheckBox(QStringLiteral("Show resolved"));
  auto* add = new QPushButton(QStringLiteral("Add"));
  add->setToolTip(QStringLiteral("Comment on the selected node or branch, or on the document"));
  auto* edit = new QPushButton(QStringLiteral("Edit"));
  auto* resolve = new QPushButton(QStringLiteral("Resolve"));
  resolve->setToolTip(QStringLiteral("Resolve the comment, or reopen a resolved one"));
  auto* remove = new QPushButton(QStringLiteral("Delete"));
  auto* buttons = new QHBoxLayout;
  for (QWidget* w : {static_cast<QWidget*>(add), static_cast<QWidget*>(edit),
                     static_cast<QWidget*>(resolve), static_cast<QWidget*>(remove)})
    buttons->addWidget(w);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(tree_);
  layout->addWidget(show_resolved_);
  layout->addLayout(buttons);

  DocumentModel* model = commander_->model();
  connect(model, &DocumentModel::commentsChanged, this, &CommentsPanel::Rebuild);
  connect(show_resolved_, &QCheckBox::toggled, this, &CommentsPanel::Rebuild);
  connect(add, &QPushButton::clicked, this, [this] {
    bool ok = false;
    QString text = QInputDialog::getMultiLineText(this, QStringLiteral("Add comment"),
                                                  QStringLiteral("Comment:"), QString(), &ok);
    if (ok && !text.trimmed().isEmpty()) AddOnSelection(text.trimmed());
  });
  auto call = [this](const QString& label,
                     std::function<client::Result<v1::Comment>(client::Client&)> f) {
    commander_->session()->Edit<v1::Comment>(
        std::move(f), this, [this, label](client::Result<v1::Comment> r) {
          if (!r.ok()) emit message(ReadableError(r.error(), label), true);
        });
  };
  connect(edit, &QPushButton::clicked, this, [this, call] {
    QString id = SelectedId();
    auto it = commander_->model()->comments().find(id.toStdString());
    if (it == commander_->model()->comments().end()) return;
    bool ok = false;
    QString text = QInputDialog::getMultiLineText(this, QStringLiteral("Edit comment"),
                                                  QStringLiteral("Comment:"),
                                                  QString::fromStdString(it->second.text), &ok);
    if (!ok) return;
    v1::EditCommentRequest req;
    req.set_document(commander_->model()->document().toStdString());
    req.set_comment(id.toStdString());
    req.set_text(text.trimmed().toStdString());
    call(QStringLiteral("Editing the comment"),
         [req](client::Client& c) { return c.EditComment(req); });
  });
  connect(resolve, &QPushButton::clicked, this, [this, call] {
    QString id = SelectedId();
    auto it = commander_->model()->comments().find(id.toStdString());
    if (it == commander_->model()->comments().end()) return;
    v1::ResolveCommentRequest req;
    req.set_document(commander_->model()->document().toStdString());
    req.set_comment(id.toStdString());
    req.set_resolved(!it->second.resolved);
    call(QStringLiteral("Resolving the comment"),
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
  connect(tree_, &QTreeWidget::itemDoubleClicked, this, [this](QTreeWidgetItem* item) {
    auto it =
        commander_->model()->comments().find(item->data(0, Qt::UserRole).toString().toStdString());
    if (it == commander_->model()->comments().end()) return;
    const client::CommentInfo& c = it->second;
    const DocumentMirror& m = commander_->model()->mirror();
    QVector3D pos(c.x, c.y, c.z);
    if (c.node && m.Has(*c.node)) {
      const NodeRecord& r = m.Node(*c.node);
      pos = QVector3D(r.x, r.y, r.z);
      commander_->SelectNodes({*c.node}, v1::SetSelectionRequest::REPLACE);
    } else if (c.branch && m.Linked(c.branch->first, c.branch->second)) {
      commander_->SelectBranches({*c.branch}, v1::SetSelectionRequest::REPLACE);
    }
    emit goTo(pos);
  });
}

QString CommentsPanel::SelectedId() const {
  QTreeWidgetItem* item = tree_->currentItem();
  return item ? item->data(0, Qt::UserRole).toString() : QString();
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

void CommentsPanel::Rebuild() {
  QString current = SelectedId();
  tree_->clear();
  int index = 0;
  for (const auto& [id, c] : commander_->model()->comments()) {
    ++index;
    if (c.resolved && !show_resolved_->isChecked()) continue;
    QString anchor = c.node ? QStringLiteral("node %1").arg(*c.node)
                     : c.branch
                         ? QStringLiteral("branch %1-%2").arg(c.branch->first).arg(c.branch->second)
                         : QStringLiteral("document");
    auto* item =
        new QTreeWidgetItem({QString::number(index), anchor, QString::fromStdString(c.author),
                             QString::fromStdString(c.text)});
    item->setData(0, Qt::UserRole, QString::fromStdString(id));
    item->setToolTip(3, QString::fromStdString(c.text));
    if (c.resolved) {
      QFont f = item->font(3);
      f.setStrikeOut(true);
      item->setFont(3, f);
    }
    tree_->addTopLevelItem(item);
    if (QString::fromStdString(id) == current) tree_->setCurrentItem(item);
  }
  for (int c = 0; c < 3; ++c) tree_->resizeColumnToContents(c);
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
    if (f >= 0) {
      bar->setRange(0, 1000);
      bar->setValue(int(f * 1000));
    }
    if (!stage.isEmpty()) label->setText(QStringLiteral("%1: %2").arg(job->title(), stage));
  });
  connect(job, &Job::done, box, [this, box] {
    --active_;
    box->deleteLater();
  });
}

}  // namespace skeletonlab::desktop
