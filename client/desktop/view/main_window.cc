#include "client/desktop/view/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QCloseEvent>
#include <QDockWidget>
#include <QMenuBar>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>

#include "client/desktop/model/review_marks.h"
#include "client/desktop/tools/operations.h"
#include "client/desktop/view/icons.h"

namespace skeletonlab::desktop {

MainWindow::MainWindow(client::ConnectionOptions options, QWidget* parent) : QMainWindow(parent) {
  setObjectName(QStringLiteral("mainWindow"));
  session_ = new Session(std::move(options), this);
  model_ = new DocumentModel(session_, this);
  commander_ = new Commander(session_, model_, this);
  viewport_ = new Viewport(model_, commander_);
  viewport_->setObjectName(QStringLiteral("viewport"));
  messages_ = new MessageBar;
  auto* central = new QWidget;
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addWidget(messages_);
  layout->addWidget(viewport_, 1);
  setCentralWidget(central);

  BuildActions();
  BuildMenus();
  BuildDocks();
  BuildStatusBar();

  connect(commander_, &Commander::error, this, &MainWindow::ShowError);
  connect(commander_, &Commander::info, messages_, &MessageBar::ShowInfo);
  connect(comments_, &CommentsPanel::message, this, [this](const QString& text, bool error) {
    if (error)
      ShowError(text);
    else
      messages_->ShowInfo(text);
  });
  connect(comments_, &CommentsPanel::goTo, this, [this](const QVector3D& p) {
    viewport_->camera().SetTarget(p);
    viewport_->update();
  });
  connect(session_, &Session::jobStarted, progress_, &ProgressPanel::Track);
  connect(model_, &DocumentModel::failed, this, [this](const QString& m) { ShowError(m); });
  connect(model_, &DocumentModel::reset, this, [this] {
    UpdateStatus();
    UpdateActions();
    CheckReady();
  });
  connect(model_, &DocumentModel::changed, this, [this] { UpdateStatus(); });
  connect(model_, &DocumentModel::selectionChanged, this, [this] {
    UpdateStatus();
    UpdateActions();
    UpdateReviewStatus();  // the caller's name is known from the first answer
  });
  connect(model_->review(), &ReviewTracker::changed, this, &MainWindow::UpdateReviewStatus);
  connect(viewport_, &Viewport::reviewChanged, this, [this] {
    UpdateActions();
    UpdateReviewStatus();
    // Reviewing goes with the comments: their dock comes to the front.
    if (viewport_->review_mode())
      if (auto* dock = findChild<QDockWidget*>(QStringLiteral("dock.comments"))) dock->raise();
  });
  connect(model_, &DocumentModel::meshChanged, this, [this] {
    UpdateStatus();
    CheckReady();
  });
  connect(model_, &DocumentModel::connectionChanged, this, [this] { UpdateStatus(); });
  connect(viewport_, &Viewport::glReady, this, &MainWindow::CheckReady);
  connect(viewport_, &Viewport::hoverChanged, status_hover_, &QLabel::setText);
  Interaction* in = viewport_->interaction();
  connect(in, &Interaction::modeChanged, this, &MainWindow::UpdateActions);
  connect(in, &Interaction::handleChanged, this, &MainWindow::UpdateActions);
  connect(in, &Interaction::addingNodeChanged, this, &MainWindow::UpdateActions);
  UpdateActions();
  UpdateStatus();
  resize(1280, 820);
}

MainWindow::~MainWindow() { model_->Close(); }

bool MainWindow::Connect() {
  QString error;
  if (!session_->Open(&error)) {
    ShowError(QStringLiteral("Cannot use these connection settings: %1").arg(error));
    return false;
  }
  UpdateStatus();
  return true;
}

void MainWindow::OpenDocument(const QString& id) {
  ready_emitted_ = false;
  model_->Open(id);
  commander_->FetchSelection();
  UpdateStatus();
  UpdateActions();
}

bool MainWindow::IsReady() const {
  if (!viewport_->gl_ready() || !model_->synced()) return false;
  if (!model_->mirror().mesh().empty() && !model_->mesh()) return false;
  return true;
}

void MainWindow::CheckReady() {
  if (!ready_emitted_ && IsReady()) {
    ready_emitted_ = true;
    emit ready();
  }
}

void MainWindow::closeEvent(QCloseEvent* e) {
  model_->Close();
  e->accept();
}

void MainWindow::ShowError(const QString& text, const std::vector<std::uint64_t>& nodes) {
  messages_->ShowError(text);
  if (!nodes.empty()) viewport_->Flash(nodes);
}

// ---------------------------------------------------------------- actions

void MainWindow::BuildActions() {
  auto* modes = new QActionGroup(this);
  auto* handles = new QActionGroup(this);
  for (const ActionSpec& spec : ActionCatalog()) {
    const QString id = spec.id;
    auto* a = new QAction(ActionIcon(id), spec.label, this);
    a->setObjectName(id);
    if (!spec.shortcut.isEmpty()) a->setShortcut(QKeySequence(spec.shortcut));
    a->setToolTip(ActionTooltip(spec));
    a->setStatusTip(spec.tip);
    a->setCheckable(spec.checkable);
    a->setShortcutContext(Qt::WindowShortcut);
    if (id.startsWith(QLatin1String("mode."))) modes->addAction(a);
    if (id.startsWith(QLatin1String("handle."))) handles->addAction(a);
    connect(a, &QAction::triggered, this, [this, id] { Trigger(id); });
    addAction(a);
    actions_[id] = a;
  }
}

void MainWindow::BuildMenus() {
  QMap<QString, QMenu*> menus;
  QToolBar* tools = addToolBar(QStringLiteral("Tools"));
  tools->setObjectName(QStringLiteral("toolbar"));
  tools->setIconSize(QSize(24, 24));
  QString last_menu;
  for (const ActionSpec& spec : ActionCatalog()) {
    if (!menus.contains(spec.menu)) menus[spec.menu] = menuBar()->addMenu(spec.menu);
    QAction* a = actions_[spec.id];
    menus[spec.menu]->addAction(a);
    if (spec.toolbar) {
      if (!last_menu.isEmpty() && last_menu != spec.menu) tools->addSeparator();
      tools->addAction(a);
      last_menu = spec.menu;
    }
  }
  tools->addSeparator();
  // The dock toggles live in the View menu.
  if (!menus.contains(QStringLiteral("View")))
    menus[QStringLiteral("View")] = menuBar()->addMenu(QStringLiteral("View"));
  menus[QStringLiteral("View")]->addSeparator();
}

void MainWindow::BuildDocks() {
  history_ = new HistoryPanel(commander_);
  comments_ = new CommentsPanel(commander_);
  presence_ = new PresencePanel(model_, session_);
  annotations_ = new AnnotationsPanel(commander_);
  struct DockSpec {
    const char* title;
    QWidget* widget;
    bool tabbed;  // shares a tabbed group with the other tabbed docks
  };
  QMenu* view = nullptr;
  for (QMenu* m : menuBar()->findChildren<QMenu*>())
    if (m->title() == QLatin1String("View")) view = m;
  QDockWidget* previous = nullptr;
  for (const DockSpec& d :
       {DockSpec{"People", presence_, false}, DockSpec{"Annotations", annotations_, false},
        DockSpec{"History", history_, true}, DockSpec{"Comments", comments_, true}}) {
    auto* dock = new QDockWidget(QString::fromUtf8(d.title), this);
    dock->setObjectName(QStringLiteral("dock.%1").arg(QString::fromUtf8(d.title).toLower()));
    dock->setWidget(d.widget);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    if (d.tabbed) {
      if (previous) tabifyDockWidget(previous, dock);
      previous = previous ? previous : dock;
    }
    if (view) view->addAction(dock->toggleViewAction());
  }
  // History shown first among the tabbed docks; the people list stays short,
  // the annotations take what their rows need.
  QDockWidget* people = nullptr;
  QDockWidget* annotations = nullptr;
  QDockWidget* history = nullptr;
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock->objectName() == QLatin1String("dock.history")) history = dock;
    if (dock->objectName() == QLatin1String("dock.people")) people = dock;
    if (dock->objectName() == QLatin1String("dock.annotations")) annotations = dock;
  }
  if (history) history->raise();
  if (people && annotations && history)
    resizeDocks({people, annotations, history}, {70, 330, 340}, Qt::Vertical);
  if (history) resizeDocks({history}, {340}, Qt::Horizontal);
}

void MainWindow::BuildStatusBar() {
  status_connection_ = new QLabel;
  status_document_ = new QLabel;
  status_counts_ = new QLabel;
  status_counts_->setObjectName(QStringLiteral("status.counts"));
  status_mode_ = new QLabel;
  status_review_ = new QLabel;
  status_review_->setObjectName(QStringLiteral("status.review"));
  status_review_->hide();
  status_hover_ = new QLabel;
  progress_ = new ProgressPanel;
  statusBar()->addWidget(status_connection_);
  statusBar()->addWidget(status_document_);
  statusBar()->addWidget(status_counts_);
  statusBar()->addWidget(status_mode_);
  statusBar()->addWidget(status_review_);
  statusBar()->addWidget(status_hover_, 1);
  statusBar()->addPermanentWidget(progress_);
}

void MainWindow::UpdateActions() {
  Interaction* in = viewport_->interaction();
  bool node_mode = in->mode() == Interaction::Mode::kNode;
  bool open = !model_->document().isEmpty();
  for (const ActionSpec& spec : ActionCatalog()) {
    QAction* a = actions_[spec.id];
    bool enabled = true;
    if (spec.scope == ActionScope::kNodeMode) enabled = node_mode;
    if (spec.scope == ActionScope::kBranchMode) enabled = !node_mode;
    if (!open && spec.needs_document) enabled = false;
    if (enabled && spec.enabled && !spec.enabled(context_)) enabled = false;
    a->setEnabled(enabled);
    if (spec.checked) a->setChecked(spec.checked(context_));
  }
  QString mode = node_mode ? QStringLiteral("Node mode") : QStringLiteral("Branch mode");
  if (viewport_->review_mode()) mode += QStringLiteral(", reviewing");
  status_mode_->setText(mode);
}

void MainWindow::UpdateReviewStatus() {
  const QString text = model_->review()->CoverageText(session_->user());
  const bool shown = viewport_->review_visible() && !text.isEmpty();
  status_review_->setText(text);
  status_review_->setToolTip(model_->review()->Details());
  status_review_->setVisible(shown);
}

void MainWindow::UpdateStatus() {
  const client::ConnectionOptions& o = session_->options();
  QString who = session_->user().isEmpty() ? QString::fromStdString(o.user) : session_->user();
  status_connection_->setText(QStringLiteral("%1%2%3")
                                  .arg(QString::fromStdString(o.address))
                                  .arg(who.isEmpty() ? QString() : QStringLiteral(" as ") + who)
                                  .arg(model_->document().isEmpty() ? QString()
                                       : model_->connected()        ? QString()
                                                             : QStringLiteral(" (connecting...)")));
  const DocumentMirror& m = model_->mirror();
  if (model_->document().isEmpty()) {
    status_document_->setText(QStringLiteral("no document"));
    status_counts_->clear();
    setWindowTitle(QStringLiteral("SkeletonLab"));
    return;
  }
  QString name = QString::fromStdString(m.name());
  status_document_->setText(QStringLiteral("%1 (%2), revision %3")
                                .arg(name.isEmpty() ? QStringLiteral("...") : name)
                                .arg(model_->document())
                                .arg(m.revision()));
  const KindCountsView& k = m.kinds();
  QString counts = QStringLiteral(
                       "%1 nodes, %2 links | %3 leaves, %4 joints, %5 branching, %6 "
                       "articulations")
                       .arg(m.node_count())
                       .arg(m.link_count())
                       .arg(k.leaf)
                       .arg(k.joint)
                       .arg(k.branching)
                       .arg(k.articulation);
  if (k.isolated) counts += QStringLiteral(", %1 isolated").arg(k.isolated);
  if (m.locked_count()) counts += QStringLiteral(", %1 locked").arg(m.locked_count());
  const SelectionSet& sel = model_->selection();
  if (!sel.empty())
    counts += QStringLiteral(" | selected: %1 nodes, %2 branches")
                  .arg(sel.nodes.size())
                  .arg(sel.branches.size());
  if (const auto& mesh = model_->mesh())
    counts += QStringLiteral(" | mesh %1 faces").arg(mesh->face_count());
  status_counts_->setText(counts);
  setWindowTitle(QStringLiteral("SkeletonLab - %1 - revision %2").arg(name).arg(m.revision()));
}

void MainWindow::Trigger(const QString& id) {
  const ActionSpec* spec = FindAction(id.toStdString());
  if (!spec || !spec->run) return;
  spec->run(context_);
  viewport_->update();
  UpdateActions();
}

}  // namespace skeletonlab::desktop
