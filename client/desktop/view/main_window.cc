#include "client/desktop/view/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMenuBar>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <fstream>

#include "client/desktop/model/error_text.h"
#include "client/desktop/tools/operations.h"
#include "client/desktop/view/dialogs.h"
#include "client/desktop/view/icons.h"

namespace skeletonlab::desktop {

namespace {

// A file transfer's bytes as the job's progress, under `stage`.
client::TransferCallback TransferProgress(Job* job, QString stage) {
  return [job, stage](std::uint64_t done, std::uint64_t total) {
    job->ReportProgress(total ? double(done) / total : -1, stage);
  };
}

v1::SkeletonFormat FormatForPath(const QString& path) {
  const QString s = QFileInfo(path).suffix().toLower();
  if (s == QLatin1String("skel")) return v1::SKEL;
  if (s == QLatin1String("cg")) return v1::CG;
  if (s == QLatin1String("cgr")) return v1::CGR;
  if (s == QLatin1String("cskel")) return v1::CSKEL;
  if (s == QLatin1String("swc")) return v1::SWC;
  if (s == QLatin1String("obj")) return v1::OBJ;
  if (s == QLatin1String("json")) return v1::JSON;
  if (s == QLatin1String("polylines") || s == QLatin1String("txt")) return v1::POLYLINES;
  return v1::SKELETON_FORMAT_UNSPECIFIED;
}

const char kSkeletonFilter[] =
    "Skeletons (*.skel *.cg *.cgr *.cskel *.swc *.obj *.json *.polylines *.txt);;All files (*)";
const char kMeshFilter[] = "Meshes (*.off *.obj *.ply *.stl);;All files (*)";

// A slide dialog sends its moves through this: one in flight, the newest
// value next, all with one merge key.
struct SlideStream {
  Commander* commander;
  std::uint64_t node;
  std::string merge_key;
  bool in_flight = false;
  std::optional<double> pending;
  void Send(double t, std::shared_ptr<SlideStream> self) {
    if (in_flight) {
      pending = t;
      return;
    }
    in_flight = true;
    Commander::ApplyOptions o;
    o.merge_key = merge_key;
    o.quiet = false;
    commander->Apply({Slide(node, t)}, QStringLiteral("Slide"), o,
                     [self](const client::Result<v1::ApplyCommandsResponse>&) {
                       self->in_flight = false;
                       if (self->pending) {
                         double next = *self->pending;
                         self->pending.reset();
                         self->Send(next, self);
                       }
                     });
  }
};

}  // namespace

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
    const QString id = QString::fromUtf8(spec.id);
    auto* a = new QAction(ActionIcon(id), QString::fromUtf8(spec.label), this);
    a->setObjectName(id);
    if (*spec.shortcut) a->setShortcut(QKeySequence(QString::fromUtf8(spec.shortcut)));
    a->setToolTip(ActionTooltip(spec));
    a->setStatusTip(QString::fromUtf8(spec.tip));
    a->setCheckable(spec.checkable);
    a->setShortcutContext(Qt::WindowShortcut);
    if (id.startsWith(QLatin1String("mode."))) modes->addAction(a);
    if (id.startsWith(QLatin1String("handle."))) handles->addAction(a);
    connect(a, &QAction::triggered, this, [this, id] { Trigger(id); });
    addAction(a);
    actions_[id] = a;
  }
  actions_[QStringLiteral("mode.node")]->setChecked(true);
  actions_[QStringLiteral("handle.none")]->setChecked(true);
  actions_[QStringLiteral("view.mesh")]->setChecked(viewport_->options().show_mesh);
  actions_[QStringLiteral("view.balls")]->setChecked(viewport_->options().show_balls);
}

void MainWindow::BuildMenus() {
  QMap<QString, QMenu*> menus;
  QToolBar* tools = addToolBar(QStringLiteral("Tools"));
  tools->setObjectName(QStringLiteral("toolbar"));
  tools->setIconSize(QSize(24, 24));
  QString last_menu;
  for (const ActionSpec& spec : ActionCatalog()) {
    QString menu = QString::fromUtf8(spec.menu);
    if (!menus.contains(menu)) menus[menu] = menuBar()->addMenu(menu);
    QAction* a = actions_[QString::fromUtf8(spec.id)];
    menus[menu]->addAction(a);
    if (spec.toolbar) {
      if (!last_menu.isEmpty() && last_menu != menu) tools->addSeparator();
      tools->addAction(a);
      last_menu = menu;
    }
  }
  tools->addSeparator();
  // The dock toggles live in the View menu.
  menus[QStringLiteral("View")]->addSeparator();
}

void MainWindow::BuildDocks() {
  history_ = new HistoryPanel(commander_);
  comments_ = new CommentsPanel(commander_);
  presence_ = new PresencePanel(model_, session_);
  struct DockSpec {
    const char* title;
    QWidget* widget;
    Qt::DockWidgetArea area;
  };
  QMenu* view = nullptr;
  for (QMenu* m : menuBar()->findChildren<QMenu*>())
    if (m->title() == QLatin1String("View")) view = m;
  QDockWidget* previous = nullptr;
  for (const DockSpec& d : {DockSpec{"People", presence_, Qt::RightDockWidgetArea},
                            DockSpec{"History", history_, Qt::RightDockWidgetArea},
                            DockSpec{"Comments", comments_, Qt::RightDockWidgetArea}}) {
    auto* dock = new QDockWidget(QString::fromUtf8(d.title), this);
    dock->setObjectName(QStringLiteral("dock.%1").arg(QString::fromUtf8(d.title).toLower()));
    dock->setWidget(d.widget);
    addDockWidget(d.area, dock);
    if (previous && std::string(d.title) != "People") tabifyDockWidget(previous, dock);
    if (std::string(d.title) != "People") previous = previous ? previous : dock;
    if (view) view->addAction(dock->toggleViewAction());
  }
  // History shown first among the tabbed docks; the people list stays short.
  QDockWidget* people = nullptr;
  QDockWidget* history = nullptr;
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock->objectName() == QLatin1String("dock.history")) history = dock;
    if (dock->objectName() == QLatin1String("dock.people")) people = dock;
  }
  if (history) history->raise();
  if (people && history) resizeDocks({people, history}, {110, 600}, Qt::Vertical);
  if (history) resizeDocks({history}, {340}, Qt::Horizontal);
}

void MainWindow::BuildStatusBar() {
  status_connection_ = new QLabel;
  status_document_ = new QLabel;
  status_counts_ = new QLabel;
  status_counts_->setObjectName(QStringLiteral("status.counts"));
  status_mode_ = new QLabel;
  status_hover_ = new QLabel;
  progress_ = new ProgressPanel;
  statusBar()->addWidget(status_connection_);
  statusBar()->addWidget(status_document_);
  statusBar()->addWidget(status_counts_);
  statusBar()->addWidget(status_mode_);
  statusBar()->addWidget(status_hover_, 1);
  statusBar()->addPermanentWidget(progress_);
}

void MainWindow::UpdateActions() {
  Interaction* in = viewport_->interaction();
  bool node_mode = in->mode() == Interaction::Mode::kNode;
  bool open = !model_->document().isEmpty();
  for (const ActionSpec& spec : ActionCatalog()) {
    QAction* a = actions_[QString::fromUtf8(spec.id)];
    bool enabled = true;
    if (spec.scope == ActionScope::kNodeMode) enabled = node_mode;
    if (spec.scope == ActionScope::kBranchMode) enabled = !node_mode;
    const QString menu = QString::fromUtf8(spec.menu);
    if (!open && (menu == QLatin1String("Node") || menu == QLatin1String("Branch") ||
                  menu == QLatin1String("Skeleton") || menu == QLatin1String("Edit") ||
                  menu == QLatin1String("Select")))
      enabled = false;
    if (!open && QString::fromUtf8(spec.id) == QLatin1String("file.export")) enabled = false;
    a->setEnabled(enabled);
  }
  actions_[QStringLiteral("mode.node")]->setChecked(node_mode);
  actions_[QStringLiteral("mode.branch")]->setChecked(!node_mode);
  actions_[QStringLiteral("handle.none")]->setChecked(in->handle() == Interaction::Handle::kNone);
  actions_[QStringLiteral("handle.move")]->setChecked(in->handle() == Interaction::Handle::kMove);
  actions_[QStringLiteral("handle.rotate")]->setChecked(in->handle() ==
                                                        Interaction::Handle::kRotate);
  actions_[QStringLiteral("add-node")]->setChecked(in->adding_node());
  status_mode_->setText(node_mode ? QStringLiteral("Node mode") : QStringLiteral("Branch mode"));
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
  Interaction* in = viewport_->interaction();
  using Preset = Camera::Preset;
  static const QMap<QString, std::function<void(MainWindow*)>> kHandlers = {
      {"file.connect", [](MainWindow* w) { w->DoConnectDialog(); }},
      {"file.open", [](MainWindow* w) { w->DoOpenDialog(); }},
      {"file.import", [](MainWindow* w) { w->DoImport(); }},
      {"file.export", [](MainWindow* w) { w->DoExport(); }},
      {"file.attach_mesh", [](MainWindow* w) { w->DoAttachMesh(); }},
      {"file.extract", [](MainWindow* w) { w->DoExtract(); }},
      {"file.picture", [](MainWindow* w) { w->DoPicture(); }},
      {"file.quit", [](MainWindow* w) { w->close(); }},
      {"edit.undo", [](MainWindow* w) { w->commander_->Undo(); }},
      {"edit.redo", [](MainWindow* w) { w->commander_->Redo(); }},
      {"edit.undo_selection", [](MainWindow* w) { w->commander_->UndoSelection(); }},
      {"edit.redo_selection", [](MainWindow* w) { w->commander_->RedoSelection(); }},
      {"copy", [](MainWindow* w) { w->DoCopy(); }},
      {"paste", [](MainWindow* w) { w->DoPaste(false); }},
      {"paste.rotated", [](MainWindow* w) { w->DoPaste(true); }},
      {"comment.add", [](MainWindow* w) { w->DoComment(); }},
      {"select.all",
       [](MainWindow* w) {
         w->commander_->SelectAll(w->viewport_->interaction()->mode() ==
                                  Interaction::Mode::kBranch);
       }},
      {"select.none", [](MainWindow* w) { w->viewport_->interaction()->Escape(); }},
      {"select.leaves", [](MainWindow* w) { w->DoSelectKind(v1::NODE_KIND_LEAF); }},
      {"select.branching", [](MainWindow* w) { w->DoSelectKind(v1::NODE_KIND_BRANCHING); }},
      {"select.articulations", [](MainWindow* w) { w->DoSelectKind(v1::NODE_KIND_ARTICULATION); }},
      {"add-node",
       [](MainWindow* w) {
         auto* in = w->viewport_->interaction();
         in->SetAddingNode(!in->adding_node());
       }},
      {"remove", [](MainWindow* w) { w->DoRemove(); }},
      {"midpoint", [](MainWindow* w) { w->DoMidpoint(); }},
      {"slide", [](MainWindow* w) { w->DoSlide(); }},
      {"link", [](MainWindow* w) { w->DoTwoNodes("link"); }},
      {"unlink", [](MainWindow* w) { w->DoTwoNodes("unlink"); }},
      {"merge", [](MainWindow* w) { w->DoMerge(); }},
      {"articulation", [](MainWindow* w) { w->DoArticulation(); }},
      {"set-radius", [](MainWindow* w) { w->DoSetRadius(); }},
      {"radius.grow", [](MainWindow* w) { w->DoScaleRadius(1.1); }},
      {"radius.shrink", [](MainWindow* w) { w->DoScaleRadius(1 / 1.1); }},
      {"move", [](MainWindow* w) { w->DoMoveBy(); }},
      {"transform", [](MainWindow* w) { w->DoTransform(); }},
      {"prune", [](MainWindow* w) { w->DoPrune(); }},
      {"remove-branch", [](MainWindow* w) { w->DoRemoveBranch(); }},
      {"remove-spurious", [](MainWindow* w) { w->DoRemoveSpurious(); }},
      {"resample", [](MainWindow* w) { w->DoResample(); }},
      {"approximate", [](MainWindow* w) { w->DoApproximate(); }},
      {"smooth", [](MainWindow* w) { w->DoSmooth(); }},
      {"cleanup-clusters", [](MainWindow* w) { w->DoCleanupClusters(); }},
      {"fix-external", [](MainWindow* w) { w->DoFixExternal(); }},
      {"recenter", [](MainWindow* w) { w->DoRecenter(); }},
      {"estimate-radii", [](MainWindow* w) { w->DoEstimateRadii(); }},
      {"pose", [](MainWindow* w) { w->DoPose(); }},
      {"transform-all", [](MainWindow* w) { w->DoTransformAll(); }},
      {"align-to-mesh", [](MainWindow* w) { w->DoAlignToMesh(); }},
      {"check", [](MainWindow* w) { w->DoCheck(); }},
      {"help.shortcuts",
       [](MainWindow* w) {
         auto* d = new ShortcutsDialog(w);
         d->setAttribute(Qt::WA_DeleteOnClose);
         d->show();
       }},
  };
  if (auto it = kHandlers.find(id); it != kHandlers.end()) {
    it.value()(this);
    return;
  }
  Renderer::Options& o = viewport_->options();
  if (id == QLatin1String("mode.node"))
    in->SetMode(Interaction::Mode::kNode);
  else if (id == QLatin1String("mode.branch"))
    in->SetMode(Interaction::Mode::kBranch);
  else if (id == QLatin1String("mode.toggle"))
    in->SetMode(in->mode() == Interaction::Mode::kNode ? Interaction::Mode::kBranch
                                                       : Interaction::Mode::kNode);
  else if (id == QLatin1String("handle.none"))
    in->SetHandle(Interaction::Handle::kNone);
  else if (id == QLatin1String("handle.move"))
    in->SetHandle(Interaction::Handle::kMove);
  else if (id == QLatin1String("handle.rotate"))
    in->SetHandle(Interaction::Handle::kRotate);
  else if (id == QLatin1String("view.front"))
    viewport_->SetPreset(Preset::kFront);
  else if (id == QLatin1String("view.side"))
    viewport_->SetPreset(Preset::kSide);
  else if (id == QLatin1String("view.top"))
    viewport_->SetPreset(Preset::kTop);
  else if (id == QLatin1String("view.fit"))
    viewport_->Fit();
  else if (id == QLatin1String("view.balls"))
    o.show_balls = actions_[id]->isChecked();
  else if (id == QLatin1String("view.mesh"))
    o.show_mesh = actions_[id]->isChecked();
  else if (id == QLatin1String("view.wireframe"))
    o.mesh_wireframe = actions_[id]->isChecked();
  viewport_->update();
  UpdateActions();
}

// ---------------------------------------------------------------- helpers

std::vector<std::uint64_t> MainWindow::SelectedNodes() const {
  std::vector<std::uint64_t> v(model_->selection().nodes.begin(), model_->selection().nodes.end());
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<LinkPair> MainWindow::SelectedBranches() const { return model_->selection().branches; }

bool MainWindow::NeedNodes(std::size_t min, std::size_t max, const QString& what) {
  std::size_t n = model_->selection().nodes.size();
  if (n >= min && n <= max) return true;
  QString count = min == max            ? QString::number(min)
                  : max > 1'000'000'000 ? QStringLiteral("at least %1").arg(min)
                                        : QStringLiteral("%1 to %2").arg(min).arg(max);
  ShowError(QStringLiteral("%1 needs %2 selected node(s); %3 selected.").arg(what, count).arg(n));
  return false;
}

bool MainWindow::NeedBranches(const QString& what) {
  if (!model_->selection().branches.empty()) return true;
  ShowError(
      QStringLiteral("%1 needs selected branches: in branch mode (B), click a branch.").arg(what));
  return false;
}

QVector3D MainWindow::Centroid(const std::vector<std::uint64_t>& nodes) const {
  QVector3D sum;
  int n = 0;
  for (std::uint64_t id : nodes) {
    if (!model_->mirror().Has(id)) continue;
    const NodeRecord& r = model_->mirror().Node(id);
    sum += QVector3D(r.x, r.y, r.z);
    ++n;
  }
  return n ? sum / float(n) : QVector3D();
}

void MainWindow::Send(std::vector<v1::Command> commands, const QString& label, bool long_running) {
  if (long_running)
    commander_->ApplyLong(std::move(commands), label);
  else
    commander_->Apply(std::move(commands), label);
}

// ---------------------------------------------------------------- file

void MainWindow::DoConnectDialog() {
  auto* d = new ConnectionDialog(session_->options(), this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d] {
    QString error;
    QString document = model_->document();
    model_->Close();
    if (!session_->Reconfigure(d->options(), &error)) {
      ShowError(QStringLiteral("Cannot use these connection settings: %1").arg(error));
      return;
    }
    messages_->ShowInfo(
        QStringLiteral("Connected to %1").arg(QString::fromStdString(d->options().address)));
    if (!document.isEmpty())
      OpenDocument(document);
    else
      DoOpenDialog();
    UpdateStatus();
  });
  d->open();
}

void MainWindow::DoOpenDialog() {
  auto* d = new OpenDocumentDialog(session_, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d] {
    if (!d->document().isEmpty()) OpenDocument(d->document());
  });
  d->open();
}

void MainWindow::DoImport() {
  QString path = QFileDialog::getOpenFileName(this, QStringLiteral("Import a skeleton"), QString(),
                                              QString::fromLatin1(kSkeletonFilter));
  if (path.isEmpty()) return;
  std::string file = path.toStdString();
  v1::ImportHeader header;
  header.set_format(FormatForPath(path));
  session_->Long<v1::ImportDocumentResponse>(
      QStringLiteral("Import %1").arg(QFileInfo(path).fileName()),
      [file, header](client::Client& c, Job* job) {
        client::CallOptions call;
        call.cancel = job->token();
        return c.ImportFile(file, header, TransferProgress(job, QStringLiteral("uploading")), call);
      },
      this,
      [this](client::Result<v1::ImportDocumentResponse> r) {
        if (!r.ok()) {
          ShowError(ReadableError(r.error(), QStringLiteral("Import")), r.error().nodes);
          return;
        }
        QStringList repairs;
        for (const v1::ImportRepair& rep : r->report().repairs())
          repairs
              << QStringLiteral("%1 x%2").arg(QString::fromStdString(rep.kind())).arg(rep.count());
        messages_->ShowInfo(QStringLiteral("Imported %1 nodes, %2 links, %3 components%4")
                                .arg(r->report().nodes())
                                .arg(r->report().links())
                                .arg(r->report().components())
                                .arg(repairs.isEmpty()
                                         ? QString()
                                         : QStringLiteral(" (repaired: %1)")
                                               .arg(repairs.join(QStringLiteral(", ")))));
        OpenDocument(QString::fromStdString(r->document().id()));
      });
}

void MainWindow::DoExport() {
  if (model_->document().isEmpty()) return;
  QString path = QFileDialog::getSaveFileName(
      this, QStringLiteral("Export the document"),
      QString::fromStdString(model_->mirror().name()) + QStringLiteral(".skel"),
      QString::fromLatin1(kSkeletonFilter));
  if (path.isEmpty()) return;
  v1::ExportDocumentRequest req;
  req.set_id(model_->document().toStdString());
  req.set_format(FormatForPath(path));
  if (req.format() == v1::SKELETON_FORMAT_UNSPECIFIED) req.set_format(v1::JSON);
  std::string file = path.toStdString();
  session_->Long<v1::ExportReport>(
      QStringLiteral("Export"),
      [req, file](client::Client& c, Job* job) -> client::Result<v1::ExportReport> {
        client::CallOptions call;
        call.cancel = job->token();
        auto r = c.ExportDocument(req, TransferProgress(job, QStringLiteral("downloading")), call);
        if (!r.ok()) return r.error();
        std::ofstream out(file, std::ios::binary);
        out.write(r->data.data(), std::streamsize(r->data.size()));
        if (!out)
          return client::Error::Make(grpc::StatusCode::INVALID_ARGUMENT, "cannot write " + file);
        return r->report;
      },
      this,
      [this, path](client::Result<v1::ExportReport> r) {
        if (!r.ok()) {
          ShowError(ReadableError(r.error(), QStringLiteral("Export")));
          return;
        }
        QStringList lost;
        for (const std::string& l : r->lost()) lost << QString::fromStdString(l);
        messages_->ShowInfo(QStringLiteral("Exported revision %1 to %2%3")
                                .arg(r->revision())
                                .arg(path)
                                .arg(lost.isEmpty()
                                         ? QString()
                                         : QStringLiteral(" (the format cannot hold: %1)")
                                               .arg(lost.join(QStringLiteral(", ")))));
      });
}

void MainWindow::DoAttachMesh() {
  if (model_->document().isEmpty()) {
    ShowError(QStringLiteral("Open a document first; the mesh is attached to it."));
    return;
  }
  QString path = QFileDialog::getOpenFileName(this, QStringLiteral("Attach a mesh"), QString(),
                                              QString::fromLatin1(kMeshFilter));
  if (path.isEmpty()) return;
  std::string file = path.toStdString();
  std::string document = model_->document().toStdString();
  session_->Long<v1::Mesh>(
      QStringLiteral("Attach mesh"),
      [file, document](client::Client& c, Job* job) -> client::Result<v1::Mesh> {
        client::CallOptions call;
        call.cancel = job->token();
        auto up = c.UploadMeshFile(file, TransferProgress(job, QStringLiteral("uploading")), call);
        if (!up.ok()) return up.error();
        v1::AttachMeshRequest req;
        req.set_document(document);
        req.set_mesh(up->id());
        return c.AttachMesh(req);
      },
      this,
      [this](client::Result<v1::Mesh> r) {
        if (!r.ok()) {
          ShowError(ReadableError(r.error(), QStringLiteral("Attaching the mesh")));
          return;
        }
        messages_->ShowInfo(QStringLiteral("Attached mesh %1: %2 faces, %3")
                                .arg(QString::fromStdString(r->name()))
                                .arg(r->faces())
                                .arg(r->closed() ? QStringLiteral("closed")
                                                 : QStringLiteral("open (inside tests refused)")));
        model_->ReloadMesh(r->id());
      });
}

void MainWindow::DoExtract() {
  QString path =
      QFileDialog::getOpenFileName(this, QStringLiteral("Extract a skeleton from a mesh"),
                                   QString(), QString::fromLatin1(kMeshFilter));
  if (path.isEmpty()) return;
  std::string file = path.toStdString();
  std::string name = QFileInfo(path).completeBaseName().toStdString();
  session_->Long<v1::ImportDocumentResponse>(
      QStringLiteral("Extract"),
      [file, name](client::Client& c, Job* job) -> client::Result<v1::ImportDocumentResponse> {
        client::CallOptions call;
        call.cancel = job->token();
        auto up = c.UploadMeshFile(file, TransferProgress(job, QStringLiteral("uploading")), call);
        if (!up.ok()) return up.error();
        v1::ExtractSkeletonRequest req;
        req.set_mesh(up->id());
        req.set_name(name);
        return c.ExtractSkeleton(
            req,
            [job](const v1::Progress& p) {
              job->ReportProgress(p.fraction(), QString::fromStdString(p.stage()));
            },
            call);
      },
      this,
      [this](client::Result<v1::ImportDocumentResponse> r) {
        if (!r.ok()) {
          if (r.error().code == grpc::StatusCode::CANCELLED)
            messages_->ShowInfo(QStringLiteral("Extraction cancelled; nothing was created"));
          else
            ShowError(ReadableError(r.error(), QStringLiteral("Extraction")));
          return;
        }
        messages_->ShowInfo(QStringLiteral("Extracted %1 nodes").arg(r->report().nodes()));
        OpenDocument(QString::fromStdString(r->document().id()));
      });
}

void MainWindow::DoPicture() {
  QString path =
      QFileDialog::getSaveFileName(this, QStringLiteral("Save picture"),
                                   QStringLiteral("skeleton.png"), QStringLiteral("PNG (*.png)"));
  if (path.isEmpty()) return;
  if (!viewport_->Grab().save(path))
    ShowError(QStringLiteral("Cannot write %1").arg(path));
  else
    messages_->ShowInfo(QStringLiteral("Saved %1").arg(path));
}

// ---------------------------------------------------------------- node mode

void MainWindow::DoRemove() {
  std::vector<std::uint64_t> nodes = SelectedNodes();
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Remove"))) return;
  const DocumentMirror& m = model_->mirror();
  if (nodes.size() == 1 && m.Has(nodes[0]) && m.Kind(nodes[0]) == NodeKind::kBranching) {
    DoRemoveBranching(nodes[0]);
    return;
  }
  Send({Remove(nodes, std::nullopt)}, QStringLiteral("Remove"), false);
}

void MainWindow::DoRemoveBranching(std::uint64_t node) {
  const DocumentMirror& m = model_->mirror();
  std::vector<std::uint64_t> neighbours = m.Neighbors(node);
  std::sort(neighbours.begin(), neighbours.end());
  auto preview = [this, node](std::optional<std::uint64_t> to,
                              std::function<void(bool, QString)> done) {
    Commander::ApplyOptions o;
    o.validate_only = true;
    o.quiet = true;
    commander_->Apply({Remove({node}, to)}, QStringLiteral("Remove"), o,
                      [done](const client::Result<v1::ApplyCommandsResponse>& r) {
                        if (!r.ok()) {
                          done(false, ReadableError(r.error(), QStringLiteral("This removal")));
                          return;
                        }
                        const v1::Delta& d = r->delta();
                        done(true, QStringLiteral("In all: %1 node(s) removed, %2 link(s) removed, "
                                                  "%3 link(s) added, %4 node(s) changed.")
                                       .arg(d.removed_nodes_size())
                                       .arg(d.removed_links_size())
                                       .arg(d.added_links_size())
                                       .arg(d.changed_nodes_size()));
                      });
  };
  auto* d = new RemoveBranchingDialog(node, neighbours, m, preview, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  Interaction* in = viewport_->interaction();
  // The neighbour being considered is shown as the selection's flash.
  connect(d, &RemoveBranchingDialog::neighbourChanged, this,
          [this](std::uint64_t id) { viewport_->Flash({id}); });
  connect(d, &RemoveBranchingDialog::pickInView, this, [in, d, neighbours] {
    in->BeginPick(
        [neighbours](std::uint64_t id) {
          return std::find(neighbours.begin(), neighbours.end(), id) != neighbours.end();
        },
        [d = QPointer<RemoveBranchingDialog>(d)](std::uint64_t id) {
          if (d) d->ChooseNeighbour(id);
        },
        QStringLiteral("Click the neighbour that receives the links (Esc cancels)"));
  });
  connect(d, &QDialog::finished, in, &Interaction::CancelPick);
  connect(d, &QDialog::accepted, this, [this, d, node] {
    Send({Remove({node}, d->transfer_to())}, QStringLiteral("Remove"), false);
  });
  d->open();
}

void MainWindow::DoMidpoint() {
  if (!NeedNodes(2, 2, QStringLiteral("Midpoint"))) return;
  auto n = SelectedNodes();
  Send({Midpoint(n[0], n[1])}, QStringLiteral("Midpoint"), false);
}

void MainWindow::DoSlide() {
  if (!NeedNodes(1, 1, QStringLiteral("Slide"))) return;
  std::uint64_t node = SelectedNodes()[0];
  const DocumentMirror& m = model_->mirror();
  if (!m.Has(node) || m.Neighbors(node).size() != 2) {
    ShowError(QStringLiteral("Slide needs a joint (a node with exactly two links); node %1 has %2.")
                  .arg(node)
                  .arg(m.Neighbors(node).size()));
    return;
  }
  std::uint64_t lo = std::min(m.Neighbors(node)[0], m.Neighbors(node)[1]);
  std::uint64_t hi = std::max(m.Neighbors(node)[0], m.Neighbors(node)[1]);
  // The joint's current t: its projection on the segment.
  const NodeRecord &a = m.Node(lo), &b = m.Node(hi), &p = m.Node(node);
  QVector3D ab(b.x - a.x, b.y - a.y, b.z - a.z), ap(p.x - a.x, p.y - a.y, p.z - a.z);
  double t = ab.lengthSquared() > 0 ? QVector3D::dotProduct(ab, ap) / ab.lengthSquared() : 0.5;
  auto* d = new SlideDialog(node, lo, hi, std::clamp(t, 0.0, 1.0), this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  auto stream = std::make_shared<SlideStream>();
  stream->commander = commander_;
  stream->node = node;
  stream->merge_key =
      "slide-" + std::to_string(node) + "-" + std::to_string(QDateTime::currentMSecsSinceEpoch());
  connect(d, &SlideDialog::slid, this, [stream](double t) { stream->Send(t, stream); });
  d->open();
}

void MainWindow::DoTwoNodes(const char* op) {
  QString label = QString::fromLatin1(op);
  label[0] = label[0].toUpper();
  if (!NeedNodes(2, 2, label)) return;
  auto n = SelectedNodes();
  Send({std::string(op) == "link" ? Link(n[0], n[1]) : Unlink(n[0], n[1])}, label, false);
}

void MainWindow::DoMerge() {
  if (!NeedNodes(2, 2, QStringLiteral("Merge"))) return;
  auto n = SelectedNodes();
  auto* d = new ParameterDialog(
      QStringLiteral("Merge nodes %1 and %2").arg(n[0]).arg(n[1]),
      QStringLiteral("The two nodes become one, which keeps every link of both (this may close a "
                     "loop or join two components)."),
      this);
  d->setObjectName(QStringLiteral("dialog.merge"));
  d->AddChoice(QStringLiteral("position"), QStringLiteral("The merged node lies"),
               {QStringLiteral("at the midpoint (keeps id %1)").arg(n[0]),
                QStringLiteral("at node %1 (keeps its id)").arg(n[0]),
                QStringLiteral("at node %1 (keeps its id)").arg(n[1])});
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, n] {
    int c = d->Choice(QStringLiteral("position"));
    v1::Command cmd = c == 2 ? Merge(n[1], n[0], true) : Merge(n[0], n[1], c == 1);
    Send({cmd}, QStringLiteral("Merge"), false);
  });
  d->open();
}

void MainWindow::DoArticulation() {
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Articulation"))) return;
  auto n = SelectedNodes();
  bool all_on = std::all_of(n.begin(), n.end(),
                            [this](std::uint64_t id) { return model_->mirror().Articulation(id); });
  Send({Articulation(n, !all_on)},
       all_on ? QStringLiteral("Articulation off") : QStringLiteral("Articulation on"), false);
}

void MainWindow::DoSetRadius() {
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Set radius"))) return;
  auto n = SelectedNodes();
  double mean = 0;
  for (std::uint64_t id : n)
    mean += model_->mirror().Has(id) ? model_->mirror().Node(id).radius : 0;
  mean /= double(n.size());
  auto* d =
      new ParameterDialog(QStringLiteral("Set radius of %1 node(s)").arg(n.size()),
                          QStringLiteral("The result must be finite and not negative."), this);
  d->setObjectName(QStringLiteral("dialog.set-radius"));
  d->AddChoice(QStringLiteral("mode"), QStringLiteral("Mode"),
               {QStringLiteral("Set to"), QStringLiteral("Scale by"), QStringLiteral("Add")});
  d->AddDouble(QStringLiteral("value"), QStringLiteral("Value"), mean, -1e9, 1e9, 5);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d->ChoiceBox(QStringLiteral("mode")), qOverload<int>(&QComboBox::currentIndexChanged), d,
          [d, mean](int mode) {
            d->SetDouble(QStringLiteral("value"), mode == 0 ? mean : mode == 1 ? 1.0 : 0.0);
          });
  connect(d, &QDialog::accepted, this, [this, d, n] {
    static const v1::SetRadiusOp::Mode kModes[] = {v1::SetRadiusOp::SET, v1::SetRadiusOp::SCALE,
                                                   v1::SetRadiusOp::ADD};
    Send({SetRadius(n, kModes[d->Choice(QStringLiteral("mode"))],
                    d->Double(QStringLiteral("value")))},
         QStringLiteral("Set radius"), false);
  });
  d->open();
}

void MainWindow::DoScaleRadius(double factor) {
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Radius"))) return;
  Send({SetRadius(SelectedNodes(), v1::SetRadiusOp::SCALE, factor)},
       factor > 1 ? QStringLiteral("Grow radius") : QStringLiteral("Shrink radius"), false);
}

void MainWindow::DoMoveBy() {
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Move"))) return;
  auto n = SelectedNodes();
  auto* d =
      new ParameterDialog(QStringLiteral("Move %1 node(s)").arg(n.size()),
                          QStringLiteral("Translate by an exact amount, in model units."), this);
  d->setObjectName(QStringLiteral("dialog.move"));
  d->AddVector(QStringLiteral("translation"), QStringLiteral("Translation (x, y, z)"), QVector3D());
  d->AddBool(QStringLiteral("keep_inside"),
             QStringLiteral("Keep inside the mesh (refused if a node would leave it)"), false);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, n] {
    Send(
        {Move(n, d->Vector(QStringLiteral("translation")), d->Bool(QStringLiteral("keep_inside")))},
        QStringLiteral("Move"), false);
  });
  d->open();
}

void MainWindow::DoTransform() {
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Transform"))) return;
  auto n = SelectedNodes();
  auto* d = new ParameterDialog(QStringLiteral("Transform %1 node(s)").arg(n.size()),
                                QStringLiteral("Rotate about the pivot, then translate."), this);
  d->setObjectName(QStringLiteral("dialog.transform"));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 1, 0));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 0, -3600, 3600, 3);
  d->AddVector(QStringLiteral("pivot"), QStringLiteral("Pivot (default: centroid)"), Centroid(n));
  d->AddVector(QStringLiteral("translation"), QStringLiteral("Translation"), QVector3D());
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, n] {
    Send({Transform(n, d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")),
                    d->Vector(QStringLiteral("pivot")), d->Vector(QStringLiteral("translation")))},
         QStringLiteral("Transform"), false);
  });
  d->open();
}

void MainWindow::DoCopy() {
  if (!NeedNodes(1, SIZE_MAX, QStringLiteral("Copy"))) return;
  auto n = SelectedNodes();
  if (n.size() == 1) {
    Send({Copy(n, n[0])}, QStringLiteral("Copy"), false);
    return;
  }
  auto* d = new ParameterDialog(
      QStringLiteral("Copy %1 nodes").arg(n.size()),
      QStringLiteral("Choose the source: the copied node that will land on (and merge into) the "
                     "destination node when you paste."),
      this);
  d->setObjectName(QStringLiteral("dialog.copy"));
  QStringList ids;
  for (std::size_t i = 0; i < std::min<std::size_t>(n.size(), 2000); ++i)
    ids << QString::number(n[i]);
  // A leaf of the copied piece is the usual choice.
  int preferred = 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(n.size(), 2000); ++i)
    if (model_->mirror().Kind(n[i]) == NodeKind::kLeaf) {
      preferred = int(i);
      break;
    }
  d->AddChoice(QStringLiteral("source"), QStringLiteral("Source node"), ids, preferred);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, n] {
    Send({Copy(n, n[std::size_t(d->Choice(QStringLiteral("source")))])}, QStringLiteral("Copy"),
         false);
  });
  d->open();
}

void MainWindow::DoPaste(bool rotated) {
  if (!NeedNodes(1, 1, QStringLiteral("Paste (onto the destination node)"))) return;
  std::uint64_t dest = SelectedNodes()[0];
  if (!rotated) {
    Send({Paste(dest, std::nullopt)}, QStringLiteral("Paste"), false);
    return;
  }
  auto* d =
      new ParameterDialog(QStringLiteral("Paste onto node %1").arg(dest),
                          QStringLiteral("Rotate the pasted copy about the destination."), this);
  d->setObjectName(QStringLiteral("dialog.paste"));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 0, 1));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 90, -3600, 3600, 3);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, dest] {
    Send({Paste(dest, std::make_pair(d->Vector(QStringLiteral("axis")),
                                     d->Double(QStringLiteral("angle"))))},
         QStringLiteral("Paste"), false);
  });
  d->open();
}

void MainWindow::DoComment() {
  const SelectionSet& sel = model_->selection();
  QString on =
      sel.nodes.size() == 1 ? QStringLiteral("node %1").arg(*sel.nodes.begin())
      : (sel.nodes.empty() && sel.branches.size() == 1)
          ? QStringLiteral("branch %1-%2").arg(sel.branches[0].first).arg(sel.branches[0].second)
          : QStringLiteral("the document");
  auto* d = new QInputDialog(this);
  d->setObjectName(QStringLiteral("dialog.comment"));
  d->setWindowTitle(QStringLiteral("Comment on %1").arg(on));
  d->setLabelText(QStringLiteral("Comment on %1:").arg(on));
  d->setOption(QInputDialog::UsePlainTextEditForTextInput);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QInputDialog::textValueSelected, this, [this](const QString& text) {
    if (!text.trimmed().isEmpty()) comments_->AddOnSelection(text.trimmed());
  });
  d->open();
}

void MainWindow::DoSelectKind(v1::NodeKind kind) {
  v1::SetSelectionRequest req;
  req.set_mode(v1::SetSelectionRequest::REPLACE);
  req.set_kind(kind);
  commander_->Select(std::move(req));
}

// ---------------------------------------------------------------- branch mode

void MainWindow::DoPrune() {
  if (!NeedBranches(QStringLiteral("Prune"))) return;
  std::vector<v1::Command> cmds;
  for (const LinkPair& b : SelectedBranches()) cmds.push_back(Prune(b));
  Send(std::move(cmds), QStringLiteral("Prune"), false);
}

void MainWindow::DoRemoveBranch() {
  if (!NeedBranches(QStringLiteral("Remove branch"))) return;
  std::vector<LinkPair> branches = SelectedBranches();
  const DocumentMirror& m = model_->mirror();
  // Internal branches (two distinct branching ends) ask where the ends merge.
  std::optional<std::pair<std::uint64_t, std::uint64_t>> internal;
  for (const LinkPair& b : branches) {
    auto path = m.Branch(b);
    if (!path || path->ring || path->looping || path->nodes.size() < 2) continue;
    std::uint64_t s = path->nodes.front(), e = path->nodes.back();
    if (m.Neighbors(s).size() >= 3 && m.Neighbors(e).size() >= 3)
      internal = std::make_pair(std::min(s, e), std::max(s, e));
  }
  if (!internal) {
    std::vector<v1::Command> cmds;
    for (const LinkPair& b : branches)
      cmds.push_back(RemoveBranch(b, v1::RemoveBranchOp::MERGE_MIDPOINT));
    Send(std::move(cmds), QStringLiteral("Remove branch"), false);
    return;
  }
  auto* d = new ParameterDialog(
      QStringLiteral("Remove internal branch"),
      QStringLiteral("An internal branch joins two branching nodes (here %1 and %2). Removing it "
                     "merges them into one node, which keeps the links of both. Where should it "
                     "be?")
          .arg(internal->first)
          .arg(internal->second),
      this);
  d->setObjectName(QStringLiteral("dialog.remove-branch"));
  d->AddChoice(QStringLiteral("policy"), QStringLiteral("Merged node"),
               {QStringLiteral("at the midpoint of the two ends"),
                QStringLiteral("at node %1 (the start: smaller id)").arg(internal->first),
                QStringLiteral("at node %1 (the end)").arg(internal->second)});
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, branches] {
    static const v1::RemoveBranchOp::InternalPolicy kPolicies[] = {
        v1::RemoveBranchOp::MERGE_MIDPOINT, v1::RemoveBranchOp::KEEP_START,
        v1::RemoveBranchOp::KEEP_END};
    std::vector<v1::Command> cmds;
    for (const LinkPair& b : branches)
      cmds.push_back(RemoveBranch(b, kPolicies[d->Choice(QStringLiteral("policy"))]));
    Send(std::move(cmds), QStringLiteral("Remove branch"), false);
  });
  d->open();
}

namespace {
// Adds the "selected branches or all" choice; index 0 = selected when any.
void AddScope(ParameterDialog* d, std::size_t selected) {
  QStringList scopes;
  if (selected) scopes << QStringLiteral("the %1 selected branch(es)").arg(selected);
  scopes << QStringLiteral("every branch");
  d->AddChoice(QStringLiteral("scope"), QStringLiteral("Apply to"), scopes);
}
bool AllBranches(ParameterDialog* d, std::size_t selected) {
  return selected == 0 || d->Choice(QStringLiteral("scope")) == 1;
}
}  // namespace

void MainWindow::DoRemoveSpurious() {
  std::vector<LinkPair> branches = SelectedBranches();
  auto* d = new ParameterDialog(
      QStringLiteral("Remove spurious branches"),
      QStringLiteral(
          "Removes every branch whose two end balls intersect (distance between the ends "
          "< scale x the sum of their radii), shortest first, until none is left."),
      this);
  d->setObjectName(QStringLiteral("dialog.remove-spurious"));
  AddScope(d, branches.size());
  d->AddOptionalDouble(QStringLiteral("scale"), QStringLiteral("Scale"), 1.0, 0, 100,
                       QStringLiteral("default (1.0)"), 3);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, branches] {
    bool all = AllBranches(d, branches.size());
    Send({RemoveSpurious(all ? std::vector<LinkPair>{} : branches,
                         d->OptionalDouble(QStringLiteral("scale")))},
         QStringLiteral("Remove spurious"), all);
  });
  d->open();
}

void MainWindow::DoResample() {
  std::vector<LinkPair> branches = SelectedBranches();
  std::size_t current = 0;
  if (branches.size() == 1)
    if (auto p = model_->mirror().Branch(branches[0])) current = p->nodes.size();
  auto* d = new ParameterDialog(
      QStringLiteral("Resample"),
      QStringLiteral("Arc-length resampling of positions and radii. Ends and articulations keep "
                     "their place; the count cannot go below them.%1")
          .arg(current ? QStringLiteral(" The branch has %1 nodes now.").arg(current) : QString()),
      this);
  d->setObjectName(QStringLiteral("dialog.resample"));
  AddScope(d, branches.size());
  d->AddChoice(QStringLiteral("target"), QStringLiteral("Target"),
               {QStringLiteral("node count per branch"), QStringLiteral("spacing (model units)"),
                QStringLiteral("percentage of the current count")});
  d->AddDouble(QStringLiteral("value"), QStringLiteral("Value"),
               current ? std::max<double>(2, current / 2) : 8, 0, 1e9, 4);
  d->AddBool(QStringLiteral("smooth"),
             QStringLiteral("Smooth curve (Catmull-Rom) instead of the polyline"), false);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, branches] {
    bool all = AllBranches(d, branches.size());
    ResampleParams p;
    p.target = static_cast<ResampleParams::Target>(d->Choice(QStringLiteral("target")));
    p.value = d->Double(QStringLiteral("value"));
    p.smooth_curve = d->Bool(QStringLiteral("smooth"));
    Send({Resample(all ? std::vector<LinkPair>{} : branches, p)}, QStringLiteral("Resample"), all);
  });
  d->open();
}

void MainWindow::DoApproximate() {
  std::vector<LinkPair> branches = SelectedBranches();
  auto* d = new ParameterDialog(
      QStringLiteral("Approximate"),
      QStringLiteral("Keeps a subset of each branch's original nodes; ends and articulations "
                     "always stay."),
      this);
  d->setObjectName(QStringLiteral("dialog.approximate"));
  AddScope(d, branches.size());
  d->AddChoice(QStringLiteral("method"), QStringLiteral("Method"),
               {QStringLiteral("Douglas-Peucker (tolerance)"),
                QStringLiteral("Radius distance (scale x sum of radii)")});
  d->AddOptionalDouble(QStringLiteral("tolerance"), QStringLiteral("Tolerance (model units)"),
                       model_->mirror().MeanRadius() * 0.5, 0, 1e9,
                       QStringLiteral("default (relative to the radii)"), 5);
  d->AddOptionalDouble(QStringLiteral("scale"), QStringLiteral("Scale"), 1.0, 0, 100,
                       QStringLiteral("default"), 3);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, branches] {
    bool all = AllBranches(d, branches.size());
    ApproximateParams p;
    p.radius_distance = d->Choice(QStringLiteral("method")) == 1;
    if (p.radius_distance)
      p.scale = d->OptionalDouble(QStringLiteral("scale"));
    else
      p.tolerance = d->OptionalDouble(QStringLiteral("tolerance"));
    Send({Approximate(all ? std::vector<LinkPair>{} : branches, p)}, QStringLiteral("Approximate"),
         all);
  });
  d->open();
}

void MainWindow::DoSmooth() {
  std::vector<LinkPair> branches = SelectedBranches();
  auto* d = new ParameterDialog(QStringLiteral("Smooth"),
                                QStringLiteral("Laplacian smoothing of the joints; ends and "
                                               "articulations stay fixed."),
                                this);
  d->setObjectName(QStringLiteral("dialog.smooth"));
  AddScope(d, branches.size());
  d->AddOptionalInt(QStringLiteral("iterations"), QStringLiteral("Iterations"), 5, 1, 10000,
                    QStringLiteral("default"));
  d->AddOptionalDouble(QStringLiteral("strength"), QStringLiteral("Strength (0..1)"), 0.5, 0, 1,
                       QStringLiteral("default"), 3);
  d->AddBool(QStringLiteral("radii"), QStringLiteral("Smooth the radii too"), false);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, branches] {
    bool all = AllBranches(d, branches.size());
    SmoothParams p;
    if (auto it = d->OptionalInt(QStringLiteral("iterations"))) p.iterations = std::uint32_t(*it);
    p.strength = d->OptionalDouble(QStringLiteral("strength"));
    p.radii = d->Bool(QStringLiteral("radii"));
    Send({Smooth(all ? std::vector<LinkPair>{} : branches, p)}, QStringLiteral("Smooth"), all);
  });
  d->open();
}

void MainWindow::DoCleanupClusters() {
  auto* d = new ParameterDialog(
      QStringLiteral("Clean up clusters"),
      QStringLiteral("Thins the nodes crowded around branching nodes (closer than scale x the sum "
                     "of their radii), the usual debris of automatic extraction."),
      this);
  d->setObjectName(QStringLiteral("dialog.cleanup-clusters"));
  d->AddOptionalDouble(QStringLiteral("scale"), QStringLiteral("Scale"), 0.85, 0, 100,
                       QStringLiteral("default (0.85)"), 3);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d] {
    Send({CleanupClusters(d->OptionalDouble(QStringLiteral("scale")))},
         QStringLiteral("Clean up clusters"), true);
  });
  d->open();
}

// ---------------------------------------------------------------- skeleton-wide

void MainWindow::DoFixExternal() {
  auto* d = new ParameterDialog(
      QStringLiteral("Fix external nodes"),
      QStringLiteral("Every node outside the mesh moves inside along the closest face's normal, by "
                     "its distance plus epsilon. Needs a closed mesh."),
      this);
  d->setObjectName(QStringLiteral("dialog.fix-external"));
  d->AddOptionalDouble(QStringLiteral("epsilon"), QStringLiteral("Epsilon (model units)"), 0.001, 0,
                       1e9, QStringLiteral("default (0.001 x bounding-box diagonal)"), 6);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d] {
    Send({FixExternal(d->OptionalDouble(QStringLiteral("epsilon")))},
         QStringLiteral("Fix external"), true);
  });
  d->open();
}

void MainWindow::DoRecenter() {
  auto n = SelectedNodes();
  auto* d = new ParameterDialog(
      QStringLiteral("Recenter"),
      QStringLiteral("Moves nodes to the centre of the mesh's section through them (the plane "
                     "facing the local skeletal direction). Needs a closed mesh."),
      this);
  d->setObjectName(QStringLiteral("dialog.recenter"));
  d->AddChoice(QStringLiteral("method"), QStringLiteral("Method"),
               {QStringLiteral("Iterative (opposite rays)"), QStringLiteral("Ellipse fit"),
                QStringLiteral("SQEM (sphere fit)"), QStringLiteral("Cutting plane")});
  QStringList scopes;
  if (!n.empty()) scopes << QStringLiteral("the %1 selected node(s)").arg(n.size());
  scopes << QStringLiteral("every node");
  d->AddChoice(QStringLiteral("scope"), QStringLiteral("Apply to"), scopes);
  d->AddOptionalInt(QStringLiteral("rays"), QStringLiteral("Rays (iterative)"), 16, 2, 4096,
                    QStringLiteral("default (16)"));
  d->AddOptionalInt(QStringLiteral("iterations"), QStringLiteral("Iterations (iterative)"), 1, 1,
                    1000, QStringLiteral("default (1)"));
  d->AddOptionalDouble(QStringLiteral("z"), QStringLiteral("Z-score limit (SQEM)"), 1.96, 0, 100,
                       QStringLiteral("default (1.96)"), 3);
  d->AddBool(QStringLiteral("radii"), QStringLiteral("Update radii"), true);
  d->AddBool(QStringLiteral("protect"),
             QStringLiteral("Protect branching zones (nodes inside a branching node's ball)"),
             false);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, n] {
    static const v1::RecenterOp::Method kMethods[] = {
        v1::RecenterOp::ITERATIVE, v1::RecenterOp::ELLIPSE_FIT, v1::RecenterOp::SQEM,
        v1::RecenterOp::CUTTING_PLANE};
    RecenterParams p;
    p.method = kMethods[d->Choice(QStringLiteral("method"))];
    if (!n.empty() && d->Choice(QStringLiteral("scope")) == 0) p.nodes = n;
    if (auto r = d->OptionalInt(QStringLiteral("rays"))) p.rays = std::uint32_t(*r);
    if (auto i = d->OptionalInt(QStringLiteral("iterations"))) p.iterations = std::uint32_t(*i);
    p.z_score_limit = d->OptionalDouble(QStringLiteral("z"));
    p.update_radii = d->Bool(QStringLiteral("radii"));
    p.protect_branching_zones = d->Bool(QStringLiteral("protect"));
    Send({Recenter(p)}, QStringLiteral("Recenter"), true);
  });
  d->open();
}

void MainWindow::DoEstimateRadii() {
  Send({EstimateRadii(SelectedNodes())}, QStringLiteral("Estimate radii"), true);
}

void MainWindow::DoPose() {
  if (!NeedNodes(1, 1, QStringLiteral("Pose (an articulation or a leaf)"))) return;
  std::uint64_t node = SelectedNodes()[0];
  auto* d = new ParameterDialog(
      QStringLiteral("Pose from node %1").arg(node),
      QStringLiteral("Rotates the part of the limb beyond the pivot rigidly; the pivot is the "
                     "nearest articulation towards the branching end, else the branching end."),
      this);
  d->setObjectName(QStringLiteral("dialog.pose"));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 0, 1));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 30, -3600, 3600, 3);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d, node] {
    Send({Pose(node, d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")))},
         QStringLiteral("Pose"), false);
  });
  d->open();
}

void MainWindow::DoTransformAll() {
  auto* d = new ParameterDialog(QStringLiteral("Transform the whole skeleton"),
                                QStringLiteral("Scale and rotate about the pivot, then translate "
                                               "(aligning the skeleton to its mesh)."),
                                this);
  d->setObjectName(QStringLiteral("dialog.transform-all"));
  d->AddVector(QStringLiteral("axis"), QStringLiteral("Rotation axis"), QVector3D(0, 1, 0));
  d->AddDouble(QStringLiteral("angle"), QStringLiteral("Angle (degrees)"), 0, -3600, 3600, 3);
  d->AddVector(QStringLiteral("translation"), QStringLiteral("Translation"), QVector3D());
  d->AddDouble(QStringLiteral("scale"), QStringLiteral("Uniform scale"), 1, 1e-6, 1e6, 5);
  std::array<double, 3> lo{}, hi{};
  QVector3D centre;
  if (model_->mirror().Bounds(&lo, &hi))
    centre = QVector3D((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  d->AddVector(QStringLiteral("pivot"), QStringLiteral("Pivot"), centre);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QDialog::accepted, this, [this, d] {
    Send({TransformAll(d->Vector(QStringLiteral("axis")), d->Double(QStringLiteral("angle")),
                       d->Vector(QStringLiteral("translation")), d->Double(QStringLiteral("scale")),
                       d->Vector(QStringLiteral("pivot")))},
         QStringLiteral("Transform all"), true);
  });
  d->open();
}

void MainWindow::DoAlignToMesh() { Send({AlignToMesh()}, QStringLiteral("Align to mesh"), true); }

void MainWindow::DoCheck() {
  if (model_->document().isEmpty()) return;
  v1::CheckDocumentRequest req;
  req.set_document(model_->document().toStdString());
  session_->Read<v1::CheckReport>(
      [req](client::Client& c) { return c.CheckDocument(req); }, this,
      [this](client::Result<v1::CheckReport> r) {
        if (!r.ok()) {
          ShowError(ReadableError(r.error(), QStringLiteral("Check")));
          return;
        }
        auto* d = new CheckDialog(*r, this);
        d->setAttribute(Qt::WA_DeleteOnClose);
        connect(d, &CheckDialog::selectNodes, this, [this](const std::vector<std::uint64_t>& n) {
          viewport_->interaction()->SetMode(Interaction::Mode::kNode);
          commander_->SelectNodes(n, v1::SetSelectionRequest::REPLACE);
        });
        connect(d, &CheckDialog::selectBranches, this, [this](const std::vector<LinkPair>& b) {
          viewport_->interaction()->SetMode(Interaction::Mode::kBranch);
          commander_->SelectBranches(b, v1::SetSelectionRequest::REPLACE);
        });
        d->show();
      });
}

}  // namespace skeletonlab::desktop
