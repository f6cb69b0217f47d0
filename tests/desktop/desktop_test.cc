// The desktop editor against a real skeletonlab-server process, driven with
// QTest events under Xvfb (Mesa's OpenGL): picking and selection, removal,
// the step-by-step removal of a branching node, resampling through its
// dialog, undo, a handle drag as one undo step, readable refusals, the
// rendered node colours, the --screenshot option, two windows (two users)
// that see each other's edits and selections and converge, a slide as one
// undo step, the generic action of an operation without an action file, and
// the annotations: colours by type and the soma's ball (in the window and
// with --screenshot), a locked node that the handle does not drag, selecting
// by tag (the annotations panel) or type, the annotation actions from their
// shortcuts, and the protection control of the automatic operations' dialogs
// (protect_types).
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QProcess>
#include <QPushButton>
#include <QRadioButton>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <chrono>
#include <cmath>
#include <map>
#include <unordered_set>

#include "client/desktop/tools/action_context.h"
#include "client/desktop/tools/operations.h"
#include "client/desktop/view/dialogs.h"
#include "client/desktop/view/renderer.h"
#include "desktop_test_util.h"

namespace skeletonlab::desktop::testing {
namespace {

class DesktopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { DesktopFixture::StartServer(); }
  static void TearDownTestSuite() { DesktopFixture::StopServer(); }

  void SetUp() override {
    ASSERT_NE(DesktopFixture::server(), nullptr);
    doc_ = DesktopFixture::CreateDocument(Star(), "star");
    ASSERT_FALSE(doc_.empty());
    client_ = DesktopFixture::Client();
  }

  // Clicks where node `id` is drawn.
  static void ClickNode(MainWindow* w, std::uint64_t id,
                        Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QPointF p;
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(id, &p)) << "node " << id << " not on screen";
    QTest::mouseClick(w->viewport(), Qt::LeftButton, mods, p.toPoint());
  }
  // Clicks the middle of the drawn link a-b.
  static void ClickLink(MainWindow* w, std::uint64_t a, std::uint64_t b) {
    QPointF pa, pb;
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(a, &pa));
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(b, &pb));
    QTest::mouseClick(w->viewport(), Qt::LeftButton, Qt::NoModifier, ((pa + pb) / 2).toPoint());
  }
  // Keys go to the active window's shortcuts, as a user's would.
  static void Key(MainWindow* w, int key, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QApplication::setActiveWindow(w);
    w->viewport()->setFocus();
    ASSERT_TRUE(WaitFor([&] { return QApplication::activeWindow() == w; }));
    QTest::keyClick(w->viewport(), Qt::Key(key), mods);
  }
  std::vector<std::uint64_t> ServerSelection(const std::string& user = "") {
    auto c = user.empty() ? client_ : DesktopFixture::Client(user);
    v1::SelectionHistoryRequest req;
    req.set_document(doc_);
    auto r = c->GetSelection(req);
    EXPECT_TRUE(r.ok());
    return r.ok() ? std::vector<std::uint64_t>(r->nodes().begin(), r->nodes().end())
                  : std::vector<std::uint64_t>{};
  }
  // The shown dialog of that name (a closed one of the same name may not be
  // deleted yet).
  template <typename T>
  static T* WaitForDialog(MainWindow* w, const QString& name) {
    T* d = nullptr;
    WaitFor([&] {
      d = nullptr;
      for (T* c : w->findChildren<T*>(name))
        if (c->isVisible()) d = c;
      return d != nullptr;
    });
    return d;
  }

  std::string doc_;
  std::shared_ptr<client::Client> client_;
};

TEST_F(DesktopTest, ClickSelectsOnTheServerAndDeleteRemovesTheNode) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 6);
  ASSERT_TRUE(WaitFor([&] { return ServerSelection() == std::vector<std::uint64_t>{6}; }));
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(6) == 1; }));
  // Shift+click adds.
  ClickNode(w.get(), 9, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] { return ServerSelection().size() == 2; }));

  // Back to one leaf, then Delete.
  ClickNode(w.get(), 6);
  ASSERT_TRUE(WaitFor([&] { return ServerSelection() == std::vector<std::uint64_t>{6}; }));
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 1; }));
  std::uint64_t before = Fetch(*client_, doc_).revision();
  Key(w.get(), Qt::Key_Delete);
  ASSERT_TRUE(WaitFor([&] { return !HasNode(Fetch(*client_, doc_).skeleton(), 6); }));
  v1::GetDocumentResponse after = Fetch(*client_, doc_);
  EXPECT_EQ(after.revision(), before + 1);
  EXPECT_EQ(after.skeleton().nodes_size(), 11);
  // The view follows the change feed.
  ASSERT_TRUE(WaitFor([&] { return !w->model()->mirror().Has(6); }));
  EXPECT_EQ(w->model()->mirror().Kind(5), NodeKind::kLeaf);
  EXPECT_EQ(w->model()->mirror().revision(), after.revision());
}

TEST_F(DesktopTest, RubberBandSelectsTheNodesInside) {
  auto w = DesktopFixture::OpenWindow(doc_);
  QPointF p4, p6;
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(4, &p4));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(6, &p6));
  QPoint from =
      (QPointF(std::min(p4.x(), p6.x()), std::min(p4.y(), p6.y())) - QPointF(8, 8)).toPoint();
  QPoint to =
      (QPointF(std::max(p4.x(), p6.x()), std::max(p4.y(), p6.y())) + QPointF(8, 8)).toPoint();
  QWidget* v = w->viewport();
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, from);
  QMouseEvent move(QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(v, &move);
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, to);
  ASSERT_TRUE(WaitFor([&] { return ServerSelection().size() == 3; }));
  std::vector<std::uint64_t> sel = ServerSelection();
  std::sort(sel.begin(), sel.end());
  EXPECT_EQ(sel, (std::vector<std::uint64_t>{4, 5, 6}));
}

TEST_F(DesktopTest, ResampleThroughItsDialogThenUndo) {
  auto w = DesktopFixture::OpenWindow(doc_);
  Key(w.get(), Qt::Key_B);  // branch mode
  ASSERT_EQ(w->viewport()->interaction()->mode(), Interaction::Mode::kBranch);
  ClickLink(w.get(), 4, 5);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().branches.size() == 1; }));
  const int nodes_before = Fetch(*client_, doc_).skeleton().nodes_size();

  Key(w.get(), Qt::Key_S);  // resample
  auto* d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.resample"));
  ASSERT_NE(d, nullptr);
  d->SetChoice(QStringLiteral("target"), 0);
  d->SetDouble(QStringLiteral("value"), 8);  // 0, 4, 5, 6 become 8 nodes
  d->accept();
  ASSERT_TRUE(WaitFor([&] {
    return Fetch(*client_, doc_).skeleton().nodes_size() == nodes_before + 4;
  })) << w->messages()->text().toStdString();
  ASSERT_TRUE(
      WaitFor([&] { return w->model()->mirror().node_count() == std::size_t(nodes_before + 4); }));
  std::uint64_t rev = Fetch(*client_, doc_).revision();

  // Ctrl+Z undoes it on the server.
  Key(w.get(), Qt::Key_Z, Qt::ControlModifier);
  ASSERT_TRUE(WaitFor([&] { return Fetch(*client_, doc_).revision() == rev + 1; }));
  v1::GetDocumentResponse undone = Fetch(*client_, doc_);
  EXPECT_EQ(undone.skeleton().nodes_size(), nodes_before);
  EXPECT_TRUE(HasLink(undone.skeleton(), 4, 5));
  EXPECT_TRUE(HasLink(undone.skeleton(), 5, 6));
  ASSERT_TRUE(
      WaitFor([&] { return w->model()->mirror().node_count() == std::size_t(nodes_before); }));
}

TEST_F(DesktopTest, BranchingNodeRemovalTransfersLinksStepByStep) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 0);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(0) == 1; }));
  Key(w.get(), Qt::Key_Delete);
  auto* d =
      WaitForDialog<RemoveBranchingDialog>(w.get(), QStringLiteral("dialog.remove-branching"));
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->step(), 0);
  d->transfer_button()->setChecked(true);
  QTest::mouseClick(d->next_button(), Qt::LeftButton);
  EXPECT_EQ(d->step(), 1);
  // Pick the neighbour in the view: node 10.
  emit d->pickInView();
  ASSERT_TRUE(w->viewport()->interaction()->picking());
  ClickNode(w.get(), 10);
  ASSERT_EQ(d->transfer_to(), std::optional<std::uint64_t>(10));
  QTest::mouseClick(d->next_button(), Qt::LeftButton);
  EXPECT_EQ(d->step(), 2);
  // The server's preview (validate only) enables Remove.
  ASSERT_TRUE(WaitFor([&] { return d->next_button()->isEnabled(); }));
  QTest::mouseClick(d->next_button(), Qt::LeftButton);
  ASSERT_TRUE(WaitFor([&] { return !HasNode(Fetch(*client_, doc_).skeleton(), 0); }));
  v1::Skeleton s = Fetch(*client_, doc_).skeleton();
  EXPECT_TRUE(HasLink(s, 10, 1));
  EXPECT_TRUE(HasLink(s, 10, 4));
  EXPECT_TRUE(HasLink(s, 10, 7));
  EXPECT_TRUE(HasLink(s, 10, 11));
  EXPECT_EQ(s.nodes_size(), 11);
}

TEST_F(DesktopTest, MoveHandleDragIsOneUndoStep) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 5);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(5) == 1; }));
  Key(w.get(), Qt::Key_W);  // move handle
  Interaction::HandleGeometry h = w->viewport()->interaction()->Handles();
  ASSERT_TRUE(h.visible);
  Camera& cam = w->viewport()->camera();
  QPointF c = cam.Project(h.pivot);
  QPointF e = cam.Project(h.pivot + QVector3D(1, 0, 0) * float(h.length));
  QPointF start = c + (e - c) * 0.7;  // on the x arrow
  QWidget* v = w->viewport();
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, start.toPoint());
  for (int i = 1; i <= 20; ++i) {
    QPointF p = start + (e - c) * (i / 20.0);
    QMouseEvent move(QEvent::MouseMove, p, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(v, &move);
    QTest::qWait(10);
  }
  QPointF end = start + (e - c);
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, end.toPoint());
  ASSERT_TRUE(WaitFor([&] { return !w->viewport()->interaction()->drag()->active(); }))
      << w->messages()->text().toStdString();
  EXPECT_GE(w->viewport()->interaction()->drag()->commands_sent(), 1);
  v1::Skeleton moved = Fetch(*client_, doc_).skeleton();
  const v1::Node* n = FindNode(moved, 5);
  ASSERT_NE(n, nullptr);
  // Dragged by one arm length along +x: about h.length model units.
  EXPECT_NEAR(n->position().x(), 2 + h.length, h.length * 0.1);
  EXPECT_NEAR(n->position().y(), -1, 1e-6);
  // The mirror shows exactly the server's position (the preview is gone).
  EXPECT_FLOAT_EQ(w->model()->mirror().Node(5).x, float(n->position().x()));

  Key(w.get(), Qt::Key_Z, Qt::ControlModifier);
  ASSERT_TRUE(WaitFor([&] {
    const v1::Node* m = FindNode(Fetch(*client_, doc_).skeleton(), 5);
    return m && m->position().x() == 2.0;
  })) << "one undo should revert the whole drag";
}

TEST_F(DesktopTest, SlideDialogIsOneUndoStep) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 2);  // the joint between 1 (y = 1) and 3 (y = 3)
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(2) == 1; }));
  std::uint64_t before = Fetch(*client_, doc_).revision();
  Key(w.get(), Qt::Key_S);
  auto* d = WaitForDialog<SlideDialog>(w.get(), QStringLiteral("dialog.slide"));
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->t(), 0.5, 1e-3);
  d->SetT(0.25);
  d->SetT(0.75);
  d->accept();
  auto y = [&] {
    const v1::Node* n = FindNode(Fetch(*client_, doc_).skeleton(), 2);
    return n ? n->position().y() : -1.0;
  };
  ASSERT_TRUE(WaitFor([&] { return std::abs(y() - 2.5) < 1e-6; }))
      << w->messages()->text().toStdString();
  Key(w.get(), Qt::Key_Z, Qt::ControlModifier);
  ASSERT_TRUE(WaitFor([&] { return std::abs(y() - 2.0) < 1e-6; }))
      << "one undo should revert the whole slide";
  // The slide's steps and their undo: the document is back where it was.
  EXPECT_GT(Fetch(*client_, doc_).revision(), before);
}

TEST_F(DesktopTest, GenericActionSendsItsOperation) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 2);  // a joint
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(2) == 1; }));
  // What an operation without an action file of its own gets: its nodes from
  // the selection, its other fields in a form.
  ActionSpec generic = GenericAction(*v1::FindOperation("articulation"));
  ActionContext context(w.get());
  generic.run(context);
  auto* d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.articulation"));
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->Bool(QStringLiteral("on")));  // true unless the caller says otherwise
  d->accept();
  ASSERT_TRUE(WaitFor([&] {
    const v1::Node* n = FindNode(Fetch(*client_, doc_).skeleton(), 2);
    return n && n->articulation();
  })) << w->messages()->text().toStdString();
}

TEST_F(DesktopTest, RefusalIsShownAsReadableMessage) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 4);
  ClickNode(w.get(), 5, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 2; }));
  Key(w.get(), Qt::Key_U);  // unlink 4-5: would split the skeleton
  ASSERT_TRUE(WaitFor([&] { return !w->messages()->last_error().isEmpty(); }));
  QString text = w->messages()->last_error();
  EXPECT_TRUE(text.contains(QStringLiteral("split"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("Unlink"))) << text.toStdString();
  EXPECT_TRUE(HasLink(Fetch(*client_, doc_).skeleton(), 4, 5));
}

TEST_F(DesktopTest, RenderedFrameShowsEveryNodeKindColour) {
  auto w = DesktopFixture::OpenWindow(doc_);
  QImage frame = w->viewport()->Grab();
  ASSERT_FALSE(frame.isNull());
  KindPixels k = CountKindPixels(frame);
  EXPECT_GT(k.red, 20) << "branching";
  EXPECT_GT(k.green, 20) << "leaves";
  EXPECT_GT(k.blue, 20) << "articulation";
  EXPECT_GT(k.neutral, 20) << "joints";

  // With nothing of a kind, its colour is absent: remove the articulation
  // flag and the blue goes.
  v1::ApplyCommandsRequest req;
  req.set_document(doc_);
  auto* a = req.add_commands()->mutable_articulation();
  a->add_nodes(1);
  a->set_on(false);
  ASSERT_TRUE(client_->ApplyCommands(req).ok());
  ASSERT_TRUE(WaitFor([&] { return w->model()->mirror().kinds().articulation == 0; }));
  EXPECT_LT(CountKindPixels(w->viewport()->Grab()).blue, 5);
}

TEST_F(DesktopTest, ScreenshotOptionWritesThePicture) {
  QTemporaryDir dir;
  QString png = dir.filePath(QStringLiteral("shot.png"));
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(
      QStringLiteral(SKELETONLAB_DESKTOP_BINARY),
      {QStringLiteral("--server"), QString::fromStdString(DesktopFixture::server()->address()),
       QStringLiteral("--document"), QString::fromStdString(doc_), QStringLiteral("--screenshot"),
       png, QStringLiteral("--size"), QStringLiteral("800x600")});
  ASSERT_TRUE(p.waitForFinished(60000));
  ASSERT_EQ(p.exitCode(), 0) << p.readAll().toStdString();
  QImage img(png);
  ASSERT_FALSE(img.isNull());
  KindPixels k = CountKindPixels(img);
  EXPECT_GT(k.red, 20);
  EXPECT_GT(k.green, 20);
  EXPECT_GT(k.blue, 20);
  EXPECT_GT(k.neutral, 20);

  // A document that does not exist: a message and exit status 1, no picture.
  QString missing = dir.filePath(QStringLiteral("missing.png"));
  p.start(QStringLiteral(SKELETONLAB_DESKTOP_BINARY),
          {QStringLiteral("--server"), QString::fromStdString(DesktopFixture::server()->address()),
           QStringLiteral("--document"), QStringLiteral("nosuchdoc"),
           QStringLiteral("--screenshot"), missing});
  ASSERT_TRUE(p.waitForFinished(60000));
  EXPECT_EQ(p.exitCode(), 1);
  EXPECT_FALSE(QFile::exists(missing));
}

TEST_F(DesktopTest, TwoDesktopsSeeEachOtherAndConverge) {
  auto alice = DesktopFixture::OpenWindow(doc_, "alice");
  auto bob = DesktopFixture::OpenWindow(doc_, "bob");

  // Alice's selection shows in Bob's window, in her colour, quickly.
  auto t0 = std::chrono::steady_clock::now();
  ClickNode(alice.get(), 8);
  ASSERT_TRUE(WaitFor([&] {
    for (const auto& p : bob->model()->others())
      if (p.user == "alice" && p.selected_nodes == std::vector<std::uint64_t>{8}) return true;
    return false;
  }));
  double selection_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(selection_ms, 1000);

  // Alice moves it; Bob sees the edit.
  Key(alice.get(), Qt::Key_G);
  auto* d = WaitForDialog<ParameterDialog>(alice.get(), QStringLiteral("dialog.move"));
  ASSERT_NE(d, nullptr);
  t0 = std::chrono::steady_clock::now();
  // The dialog's vector fields are set through its spin boxes.
  auto boxes = d->findChildren<QDoubleSpinBox*>();
  ASSERT_GE(boxes.size(), 3);
  boxes[1]->setValue(0.5);  // y
  d->accept();
  ASSERT_TRUE(WaitFor([&] {
    return bob->model()->mirror().Has(8) &&
           std::abs(bob->model()->mirror().Node(8).y - (-0.5f)) < 1e-5;
  }));
  double edit_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(edit_ms, 1000);

  // Both edit at once; afterwards both windows equal the server, node for node.
  ClickNode(bob.get(), 11);
  ASSERT_TRUE(WaitFor([&] { return bob->model()->selection().nodes.count(11) == 1; }));
  Key(bob.get(), Qt::Key_Delete);
  ClickNode(alice.get(), 3);
  ASSERT_TRUE(WaitFor([&] { return alice->model()->selection().nodes.count(3) == 1; }));
  Key(alice.get(), Qt::Key_BracketRight);  // grow radius
  v1::GetDocumentResponse server;
  ASSERT_TRUE(WaitFor([&] {
    server = Fetch(*client_, doc_);
    return alice->model()->revision() == server.revision() &&
           bob->model()->revision() == server.revision() && !HasNode(server.skeleton(), 11) &&
           FindNode(server.skeleton(), 3) && FindNode(server.skeleton(), 3)->radius() > 0.16;
  }));
  for (MainWindow* w : {alice.get(), bob.get()}) {
    const DocumentMirror& m = w->model()->mirror();
    EXPECT_EQ(m.node_count(), std::size_t(server.skeleton().nodes_size()));
    EXPECT_EQ(m.link_count(), std::size_t(server.skeleton().links_size()));
    for (const v1::Node& n : server.skeleton().nodes()) {
      ASSERT_TRUE(m.Has(n.id()));
      EXPECT_FLOAT_EQ(m.Node(n.id()).x, float(n.position().x()));
      EXPECT_FLOAT_EQ(m.Node(n.id()).y, float(n.position().y()));
      EXPECT_FLOAT_EQ(m.Node(n.id()).radius, float(n.radius()));
      EXPECT_EQ(m.Articulation(n.id()), n.articulation());
    }
    for (const v1::Link& l : server.skeleton().links()) EXPECT_TRUE(m.Linked(l.a(), l.b()));
  }
}

TEST_F(DesktopTest, UndoConflictIsExplained) {
  auto alice = DesktopFixture::OpenWindow(doc_, "alice");
  auto bob = DesktopFixture::OpenWindow(doc_, "bob");
  ClickNode(alice.get(), 2);
  ASSERT_TRUE(WaitFor([&] { return alice->model()->selection().nodes.count(2) == 1; }));
  Key(alice.get(), Qt::Key_BracketRight);  // alice grows node 2
  ASSERT_TRUE(WaitFor([&] { return bob->model()->mirror().Node(2).radius > 0.16f; }));
  ClickNode(bob.get(), 2);
  ASSERT_TRUE(WaitFor([&] { return bob->model()->selection().nodes.count(2) == 1; }));
  Key(bob.get(), Qt::Key_BracketLeft);  // then bob shrinks it
  ASSERT_TRUE(WaitFor([&] { return alice->model()->mirror().Node(2).radius < 0.16f; }));
  Key(alice.get(), Qt::Key_Z, Qt::ControlModifier);
  ASSERT_TRUE(WaitFor([&] { return !alice->messages()->last_error().isEmpty(); }));
  QString text = alice->messages()->last_error();
  EXPECT_TRUE(text.contains(QStringLiteral("bob"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("node 2"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("Undo"))) << text.toStdString();
}

TEST_F(DesktopTest, HistoryPanelListsRevisionsAndRestores) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 9);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(9) == 1; }));
  Key(w.get(), Qt::Key_Delete);
  ASSERT_TRUE(WaitFor([&] { return !w->model()->mirror().Has(9); }));
  QTreeWidget* tree = w->history()->tree();
  ASSERT_TRUE(WaitFor([&] { return tree->topLevelItemCount() >= 2; }));
  EXPECT_EQ(tree->topLevelItem(0)->text(2), QStringLiteral("remove"));
  // Restore the revision before the removal.
  tree->setCurrentItem(tree->topLevelItem(1));
  w->history()->RestoreSelected();
  ASSERT_TRUE(WaitFor([&] { return w->model()->mirror().Has(9); }));
  EXPECT_TRUE(HasNode(Fetch(*client_, doc_).skeleton(), 9));
  // Read from the server, the restore's row names the revision it restored.
  w->history()->Reload();
  ASSERT_TRUE(WaitFor([&] {
    return tree->topLevelItemCount() >= 3 &&
           tree->topLevelItem(0)->text(2).startsWith(QStringLiteral("restore of "));
  })) << tree->topLevelItem(0)->text(2).toStdString();
}

TEST_F(DesktopTest, ColourByTypeGivesTheSomaItsOwnColourAndABall) {
  // Node 0 (the branching centre) a soma, the right arm an axon, the left
  // arm a basal dendrite; the rest undefined.
  SetTypes(*client_, doc_, {0}, 1);
  SetTypes(*client_, doc_, {4, 5, 6}, 2);
  SetTypes(*client_, doc_, {7, 8, 9}, 3);
  auto w = DesktopFixture::OpenWindow(doc_);
  const DocumentMirror& m = w->model()->mirror();
  ASSERT_EQ(m.Type(0), 1u);
  EXPECT_EQ(m.type_counts(),
            (std::map<std::uint32_t, std::uint64_t>{{0, 5}, {1, 1}, {2, 3}, {3, 3}}));
  QPointF soma, leaf6, leaf9, leaf3;
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(0, &soma));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(6, &leaf6));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(9, &leaf9));
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(3, &leaf3));
  auto green = [](QColor c) {
    return c.green() > 110 && c.red() < 100 && c.green() > c.red() + 40;
  };

  // By kind (the default): leaves green, and already a soma ball at node 0.
  QImage kind = w->viewport()->Grab();
  EXPECT_GT(CountNear(kind, leaf6, 3, green), 5) << "leaf 6 by kind";
  EXPECT_GT(CountNear(kind, soma, 10, IsSomaColour), 150) << "the soma's ball";

  // By type (V): the soma charcoal, the axon red, the dendrite blue; each
  // type's colour on its nodes only.
  QAction* by_type = w->action(QStringLiteral("view.color_by_type"));
  ASSERT_NE(by_type, nullptr);
  Key(w.get(), Qt::Key_V);
  ASSERT_TRUE(by_type->isChecked());
  ASSERT_TRUE(w->viewport()->options().color_by_type);
  QImage type = w->viewport()->Grab();
  EXPECT_GT(CountNear(type, leaf6, 3, IsAxonColour), 5) << "axon leaf 6";
  EXPECT_EQ(CountNear(type, leaf6, 3, green), 0);
  EXPECT_GT(CountNear(type, leaf9, 3, IsBasalColour), 5) << "dendrite leaf 9";
  EXPECT_EQ(CountNear(type, leaf9, 3, IsAxonColour), 0);
  // (At its centre: the shaded rim of any node is dark, though never tinted
  // like the soma.)
  EXPECT_EQ(CountNear(type, leaf3, 1.5, IsSomaColour), 0)
      << "an undefined node is not soma-coloured";
  EXPECT_EQ(CountNear(type, leaf3, 1.5, IsAxonColour), 0);
  // The soma: a ball of at least the node's radius on screen (0.15 here), in
  // its own colour, which no other type shares.
  const double radius_px =
      0.15 / w->viewport()->camera().WorldPerPixel(w->viewport()->camera().distance());
  EXPECT_GT(CountNear(type, soma, std::max(radius_px * 0.8, 8.0), IsSomaColour),
            int(3.14 * std::pow(std::max(radius_px * 0.8, 8.0), 2) * 0.8))
      << "soma ball, radius " << radius_px << " px";
  EXPECT_FALSE(IsSomaColour(TypeColor(0)));
  EXPECT_FALSE(IsSomaColour(TypeColor(2)));
  EXPECT_FALSE(IsSomaColour(TypeColor(3)));
  EXPECT_NE(TypeColor(1), TypeColor(7));

  // Zoomed far out the ball keeps a readable size.
  w->viewport()->camera().Zoom(-12);
  w->viewport()->update();
  ASSERT_TRUE(w->viewport()->NodeScreenPosition(0, &soma));
  EXPECT_GT(CountNear(w->viewport()->Grab(), soma, 6, IsSomaColour), 80) << "soma ball far away";

  // Back to kinds (V again).
  Key(w.get(), Qt::Key_V);
  EXPECT_FALSE(w->viewport()->options().color_by_type);
}

TEST_F(DesktopTest, ScreenshotOptionColoursByTypeWithALegend) {
  SetTypes(*client_, doc_, {0}, 1);
  SetTypes(*client_, doc_, {4, 5, 6}, 2);
  SetTypes(*client_, doc_, {7, 8, 9}, 9);  // custom
  QTemporaryDir dir;
  QString kind_png = dir.filePath(QStringLiteral("kind.png"));
  QString type_png = dir.filePath(QStringLiteral("type.png"));
  for (const QString& by : {QStringLiteral("kind"), QStringLiteral("type")}) {
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(
        QStringLiteral(SKELETONLAB_DESKTOP_BINARY),
        {QStringLiteral("--server"), QString::fromStdString(DesktopFixture::server()->address()),
         QStringLiteral("--document"), QString::fromStdString(doc_), QStringLiteral("--colour-by"),
         by, QStringLiteral("--screenshot"), by == QLatin1String("kind") ? kind_png : type_png,
         QStringLiteral("--size"), QStringLiteral("800x600")});
    ASSERT_TRUE(p.waitForFinished(60000));
    ASSERT_EQ(p.exitCode(), 0) << p.readAll().toStdString();
  }
  QImage kind(kind_png), type(type_png);
  ASSERT_FALSE(kind.isNull());
  ASSERT_FALSE(type.isNull());
  // By kind the leaves are green; by type no node is (type 9's hue is not
  // green either), and the legend (top right) lists the four types.
  EXPECT_GT(CountKindPixels(kind).green, 20);
  EXPECT_GT(CountKindPixels(type).red, 20) << "axon";
  auto legend_region = [](const QImage& img) { return img.copy(img.width() - 200, 0, 200, 140); };
  auto non_background = [](const QImage& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        QColor c(img.pixel(x, y));
        if (std::abs(c.red() - 236) + std::abs(c.green() - 239) + std::abs(c.blue() - 243) > 30)
          ++n;
      }
    return n;
  };
  EXPECT_GT(non_background(legend_region(type)), non_background(legend_region(kind)) + 200)
      << "the legend";
  // An unknown colouring is refused.
  QProcess bad;
  bad.start(QStringLiteral(SKELETONLAB_DESKTOP_BINARY),
            {QStringLiteral("--colour-by"), QStringLiteral("hue")});
  ASSERT_TRUE(bad.waitForFinished(60000));
  EXPECT_EQ(bad.exitCode(), 2);
}

TEST_F(DesktopTest, LockedNodeDoesNotStartADrag) {
  v1::ApplyCommandsRequest lock;
  lock.set_document(doc_);
  lock.add_commands()->mutable_lock()->add_nodes(5);
  ASSERT_TRUE(client_->ApplyCommands(lock).ok());
  auto w = DesktopFixture::OpenWindow(doc_);
  ASSERT_TRUE(w->model()->mirror().Locked(5));
  ClickNode(w.get(), 5);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.count(5) == 1; }));
  // The annotations panel says it.
  EXPECT_TRUE(w->annotations()->selection_label()->text().contains(QStringLiteral("locked")))
      << w->annotations()->selection_label()->text().toStdString();
  EXPECT_FALSE(w->annotations()->selection_label()->text().contains(QStringLiteral("not locked")));
  Key(w.get(), Qt::Key_W);  // move handle
  Interaction::HandleGeometry h = w->viewport()->interaction()->Handles();
  ASSERT_TRUE(h.visible);
  EXPECT_TRUE(h.locked) << "the handle shows the lock";
  const std::uint64_t revision = Fetch(*client_, doc_).revision();

  Camera& cam = w->viewport()->camera();
  QPointF c = cam.Project(h.pivot);
  QPointF e = cam.Project(h.pivot + QVector3D(1, 0, 0) * float(h.length));
  QPointF start = c + (e - c) * 0.7;
  QWidget* v = w->viewport();
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, start.toPoint());
  EXPECT_FALSE(w->viewport()->interaction()->drag()->active()) << "no drag begins";
  for (int i = 1; i <= 10; ++i) {
    QMouseEvent move(QEvent::MouseMove, start + (e - c) * (i / 10.0), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(v, &move);
  }
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, (start + (e - c)).toPoint());
  QCoreApplication::processEvents();
  EXPECT_FALSE(w->viewport()->interaction()->drag()->active());
  EXPECT_EQ(w->viewport()->interaction()->drag()->commands_sent(), 0);
  QString text = w->messages()->last_error();
  EXPECT_TRUE(text.contains(QStringLiteral("node 5 is locked"))) << text.toStdString();
  EXPECT_TRUE(text.contains(QStringLiteral("Unlock"))) << text.toStdString();
  // Nothing reached the server; the rubber band did not start either.
  QTest::qWait(200);
  v1::GetDocumentResponse after = Fetch(*client_, doc_);
  EXPECT_EQ(after.revision(), revision);
  EXPECT_EQ(FindNode(after.skeleton(), 5)->position().x(), 2.0);
  EXPECT_EQ(w->model()->selection().nodes, (std::unordered_set<std::uint64_t>{5}));

  // Unlocked (Alt+L), the same drag moves it.
  Key(w.get(), Qt::Key_L, Qt::AltModifier);
  ASSERT_TRUE(WaitFor([&] { return !w->model()->mirror().Locked(5); }))
      << w->messages()->text().toStdString();
  h = w->viewport()->interaction()->Handles();
  EXPECT_FALSE(h.locked);
  c = cam.Project(h.pivot);
  e = cam.Project(h.pivot + QVector3D(1, 0, 0) * float(h.length));
  start = c + (e - c) * 0.7;
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, start.toPoint());
  EXPECT_TRUE(w->viewport()->interaction()->drag()->active());
  for (int i = 1; i <= 10; ++i) {
    QMouseEvent move(QEvent::MouseMove, start + (e - c) * (i / 10.0), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(v, &move);
    QTest::qWait(10);
  }
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, (start + (e - c)).toPoint());
  ASSERT_TRUE(WaitFor([&] { return !w->viewport()->interaction()->drag()->active(); }));
  EXPECT_GT(FindNode(Fetch(*client_, doc_).skeleton(), 5)->position().x(), 2.0 + h.length * 0.5);
}

TEST_F(DesktopTest, SelectByTagOrTypeSelectsOnTheServer) {
  v1::ApplyCommandsRequest tag;
  tag.set_document(doc_);
  auto* op = tag.add_commands()->mutable_tag();
  for (std::uint64_t n : {4, 5, 6}) op->add_nodes(n);
  op->set_tag("right arm");
  ASSERT_TRUE(client_->ApplyCommands(tag).ok());
  SetTypes(*client_, doc_, {7, 8, 9}, 3);
  auto w = DesktopFixture::OpenWindow(doc_);
  auto sorted = [](std::vector<std::uint64_t> v) {
    std::sort(v.begin(), v.end());
    return v;
  };

  // The panel lists the tag with its count; a click on it selects its nodes
  // (SetSelectionRequest.tag).
  AnnotationsPanel* panel = w->annotations();
  QTreeWidgetItem* item = panel->TagItem(QStringLiteral("right arm"));
  ASSERT_NE(item, nullptr);
  EXPECT_EQ(item->text(1), QStringLiteral("3"));
  QTreeWidget* tree = panel->tree();
  ASSERT_TRUE(tree->isVisible());
  tree->scrollToItem(item);
  QTest::mouseClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier,
                    tree->visualItemRect(item).center());
  ASSERT_TRUE(WaitFor([&] {
    return sorted(ServerSelection()) == std::vector<std::uint64_t>{4, 5, 6};
  }));
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 3; }));
  EXPECT_TRUE(panel->selection_label()->text().contains(QStringLiteral("right arm")))
      << panel->selection_label()->text().toStdString();

  // Select by type (Alt+Y): the dialog offers the types present; the basal
  // dendrite replaces the selection.
  Key(w.get(), Qt::Key_Y, Qt::AltModifier);
  auto* d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.select-type"));
  ASSERT_NE(d, nullptr);
  QComboBox* types = d->ChoiceBox(QStringLiteral("type"));
  int basal = types->findText(QStringLiteral("Basal dendrite (3): 3 nodes"));
  ASSERT_GE(basal, 0);
  d->SetChoice(QStringLiteral("type"), basal);
  EXPECT_EQ(d->Int(QStringLiteral("number")), 3);
  d->accept();
  ASSERT_TRUE(WaitFor([&] {
    return sorted(ServerSelection()) == std::vector<std::uint64_t>{7, 8, 9};
  }));

  // Select by tag (Alt+K), added to the selection.
  Key(w.get(), Qt::Key_K, Qt::AltModifier);
  d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.select-tag"));
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->Text(QStringLiteral("tag")), QStringLiteral("right arm"));
  d->SetBool(QStringLiteral("add"), true);
  d->accept();
  ASSERT_TRUE(WaitFor(
      [&] { return sorted(ServerSelection()) == std::vector<std::uint64_t>{4, 5, 6, 7, 8, 9}; }));
}

TEST_F(DesktopTest, AnnotationActionsFromTheirShortcuts) {
  auto w = DesktopFixture::OpenWindow(doc_);
  ClickNode(w.get(), 2);
  ClickNode(w.get(), 3, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 2; }));
  auto node = [&](std::uint64_t id) {
    v1::GetDocumentResponse d = Fetch(*client_, doc_);
    const v1::Node* n = FindNode(d.skeleton(), id);
    return n ? *n : v1::Node();
  };

  // Y: set type, by its name (the number follows).
  Key(w.get(), Qt::Key_Y);
  auto* d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.set-type"));
  ASSERT_NE(d, nullptr);
  QComboBox* names = d->ChoiceBox(QStringLiteral("name"));
  int apical = names->findText(QStringLiteral("Apical dendrite (4)"));
  ASSERT_GE(apical, 0);
  d->SetChoice(QStringLiteral("name"), apical);
  EXPECT_EQ(d->Int(QStringLiteral("type")), 4);
  d->accept();
  ASSERT_TRUE(WaitFor([&] { return node(2).type() == 4 && node(3).type() == 4; }))
      << w->messages()->text().toStdString();
  ASSERT_TRUE(WaitFor(
      [&] { return w->model()->mirror().Type(2) == 4 && w->model()->mirror().Type(3) == 4; }));
  // ... or by a number (custom).
  Key(w.get(), Qt::Key_Y);
  d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.set-type"));
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->Int(QStringLiteral("type")), 4);  // the selection's type
  d->SetInt(QStringLiteral("type"), 12);
  EXPECT_EQ(d->ChoiceBox(QStringLiteral("name"))->currentText(),
            QStringLiteral("Custom (the number below)"));
  d->accept();
  ASSERT_TRUE(WaitFor([&] { return node(3).type() == 12; }));
  ASSERT_TRUE(WaitFor([&] { return w->model()->mirror().Type(3) == 12; }));

  // K: tag.
  Key(w.get(), Qt::Key_K);
  d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.tag"));
  ASSERT_NE(d, nullptr);
  d->SetText(QStringLiteral("tag"), QStringLiteral(" to check "));
  d->accept();
  ASSERT_TRUE(WaitFor([&] {
    return node(2).tags_size() == 1 && node(2).tags(0) == "to check" && node(3).tags_size() == 1;
  })) << w->messages()->text().toStdString();
  ASSERT_TRUE(WaitFor([&] { return w->model()->mirror().tag_counts().count("to check") == 1; }));

  // Shift+L: lock; the panel shows it on the selection.
  Key(w.get(), Qt::Key_L, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] { return node(2).locked() && node(3).locked(); }));
  ASSERT_TRUE(WaitFor([&] { return w->model()->mirror().locked_count() == 2; }));
  QString label = w->annotations()->selection_label()->text();
  EXPECT_TRUE(label.contains(QStringLiteral("2 locked"))) << label.toStdString();
  EXPECT_TRUE(label.contains(QStringLiteral("to check"))) << label.toStdString();
  // A locked node refuses an explicit edit, readably (Delete).
  Key(w.get(), Qt::Key_Delete);
  ASSERT_TRUE(WaitFor([&] { return !w->messages()->last_error().isEmpty(); }));
  EXPECT_TRUE(w->messages()->last_error().contains(QStringLiteral("locked")))
      << w->messages()->last_error().toStdString();
  EXPECT_TRUE(HasNode(Fetch(*client_, doc_).skeleton(), 3));

  // Shift+K: untag (the tags the selection carries).
  Key(w.get(), Qt::Key_K, Qt::ShiftModifier);
  d = WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.untag"));
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->ChoiceBox(QStringLiteral("tag"))->currentText(),
            QStringLiteral("to check (2 of 2)"));
  d->accept();
  ASSERT_TRUE(WaitFor([&] { return node(2).tags_size() == 0 && node(3).tags_size() == 0; }));

  // Alt+L: unlock.
  Key(w.get(), Qt::Key_L, Qt::AltModifier);
  ASSERT_TRUE(WaitFor([&] { return !node(2).locked() && !node(3).locked(); }));
  ASSERT_TRUE(WaitFor([&] { return w->model()->mirror().locked_count() == 0; }));
}

// The protection control of remove-spurious's dialog (every automatic
// operation's dialog has the same one): the default keeps a spurious soma
// branch, "Keep these types" refuses a bad list and keeps what it names, "Keep
// only locked nodes" removes it.
TEST_F(DesktopTest, ProtectionChoiceOfAnAutomaticOperationsDialog) {
  // The down arm 0-10-11 becomes spurious (end balls 0.15 + 2.3 > 2.4 apart)
  // and a soma.
  v1::ApplyCommandsRequest grow;
  grow.set_document(doc_);
  auto* radius = grow.add_commands()->mutable_set_radius();
  radius->add_nodes(11);
  radius->set_value(2.3);
  ASSERT_TRUE(client_->ApplyCommands(grow).ok());
  SetTypes(*client_, doc_, {10, 11}, 1);
  auto w = DesktopFixture::OpenWindow(doc_);
  Key(w.get(), Qt::Key_B);  // branch mode, nothing selected: every branch
  auto open = [&] {
    Key(w.get(), Qt::Key_X);
    return WaitForDialog<ParameterDialog>(w.get(), QStringLiteral("dialog.remove-spurious"));
  };

  // The default: protect_types unset, the soma branch kept and said so.
  ParameterDialog* d = open();
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->ChoiceBox(QStringLiteral("protect"))->currentText(),
            QStringLiteral("Keep somas (default)"));
  EXPECT_FALSE(d->TextBox(QStringLiteral("protect_types"))->isEnabled());
  EXPECT_FALSE(Protection(d).has_value());
  d->accept();
  ASSERT_TRUE(WaitFor([&] {
    return w->messages()->text().contains(QStringLiteral("Remove spurious")) &&
           w->messages()->text().contains(QStringLiteral("kept as they were"));
  })) << w->messages()->text().toStdString();
  EXPECT_TRUE(HasNode(Fetch(*client_, doc_).skeleton(), 11));
  EXPECT_TRUE(HasNode(Fetch(*client_, doc_).skeleton(), 10));

  // A list: a name the API does not have is refused in the dialog, which
  // stays open; numbers and names in any spelling are accepted.
  d = open();
  ASSERT_NE(d, nullptr);
  d->SetChoice(QStringLiteral("protect"), 2);
  EXPECT_TRUE(d->TextBox(QStringLiteral("protect_types"))->isEnabled());
  d->SetText(QStringLiteral("protect_types"), QStringLiteral("2, dendrite"));
  d->accept();
  EXPECT_TRUE(d->isVisible());
  EXPECT_TRUE(d->error().contains(QStringLiteral("dendrite"))) << d->error().toStdString();
  d->SetText(QStringLiteral("protect_types"), QStringLiteral("Soma, axon, basal_dendrite, 12, 2"));
  std::optional<v1::TypeSet> listed = Protection(d);
  ASSERT_TRUE(listed.has_value());
  EXPECT_EQ(std::vector<std::uint32_t>(listed->types().begin(), listed->types().end()),
            (std::vector<std::uint32_t>{1, 2, 3, 12}));
  d->accept();
  EXPECT_FALSE(d->isVisible());
  // Sent at once; the soma is among the types kept.
  ASSERT_GT(w->commander()->in_flight(), 0);
  ASSERT_TRUE(WaitFor([&] { return w->commander()->in_flight() == 0; }));
  EXPECT_TRUE(w->messages()->text().contains(QStringLiteral("kept as they were")))
      << w->messages()->text().toStdString();
  EXPECT_TRUE(HasNode(Fetch(*client_, doc_).skeleton(), 11));

  // Keep only locked nodes: an empty set, and the soma branch goes.
  d = open();
  ASSERT_NE(d, nullptr);
  d->SetChoice(QStringLiteral("protect"), 1);
  ASSERT_TRUE(Protection(d).has_value());
  EXPECT_EQ(Protection(d)->types_size(), 0);
  d->accept();
  ASSERT_TRUE(WaitFor([&] { return !HasNode(Fetch(*client_, doc_).skeleton(), 11); }))
      << w->messages()->text().toStdString();
  v1::GetDocumentResponse after = Fetch(*client_, doc_);
  EXPECT_FALSE(HasNode(after.skeleton(), 10));
  EXPECT_TRUE(HasNode(after.skeleton(), 0));
  EXPECT_TRUE(HasNode(after.skeleton(), 9));
}

}  // namespace
}  // namespace skeletonlab::desktop::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QSurfaceFormat format;
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
