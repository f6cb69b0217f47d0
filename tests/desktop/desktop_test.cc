// The desktop editor against a real skeletonlab-server process, driven with
// QTest events under Xvfb (Mesa's OpenGL): picking and selection, removal,
// the step-by-step removal of a branching node, resampling through its
// dialog, undo, a handle drag as one undo step, readable refusals, the
// rendered node colours, the --screenshot option, two windows (two users)
// that see each other's edits and selections and converge, a slide as one
// undo step, and the generic action of an operation without an action file.
#include <gtest/gtest.h>

#include <QApplication>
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

#include "client/desktop/tools/action_context.h"
#include "client/desktop/tools/operations.h"
#include "client/desktop/view/dialogs.h"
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
  template <typename T>
  static T* WaitForDialog(MainWindow* w, const QString& name) {
    T* d = nullptr;
    WaitFor([&] {
      d = w->findChild<T*>(name);
      return d && d->isVisible();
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
