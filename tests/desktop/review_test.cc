// The desktop's part of reviewing as a team, against a real
// skeletonlab-server under Xvfb: review mode's keys mark and clear on the
// server (the selection, or the branch under the cursor) and the status bar
// shows the coverage; reviewers are drawn in their presence colours and
// stale marks as dashed rings; next unreviewed (the caller's, the team's)
// selects and frames the right nodes; the comments panel shows threads
// (a reply from the panel nested under its comment), filters, who resolved a
// comment, and the orphaned marker once the comment's node is removed; the
// members dialog shares the document with a viewer, changes the role and
// removes them, and is read-only for anyone but the owner.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <QTreeWidget>
#include <algorithm>
#include <set>

#include "client/desktop/model/review_marks.h"
#include "client/desktop/view/dialogs.h"
#include "desktop_test_util.h"

namespace skeletonlab::desktop::testing {
namespace {

class DesktopReviewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { DesktopFixture::StartServer(); }
  static void TearDownTestSuite() { DesktopFixture::StopServer(); }

  void SetUp() override {
    ASSERT_NE(DesktopFixture::server(), nullptr);
    doc_ = DesktopFixture::CreateDocument(Star(), "star");
    ASSERT_FALSE(doc_.empty());
    client_ = DesktopFixture::Client();
  }

  static void Key(MainWindow* w, int key, Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QApplication::setActiveWindow(w);
    w->viewport()->setFocus();
    ASSERT_TRUE(WaitFor([&] { return QApplication::activeWindow() == w; }));
    QTest::keyClick(w->viewport(), Qt::Key(key), mods);
  }
  static void ClickNode(MainWindow* w, std::uint64_t id,
                        Qt::KeyboardModifiers mods = Qt::NoModifier) {
    QPointF p;
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(id, &p)) << "node " << id << " not on screen";
    QTest::mouseClick(w->viewport(), Qt::LeftButton, mods, p.toPoint());
  }
  // Moves the mouse (no button) to the middle of the drawn link a-b.
  static void HoverLink(MainWindow* w, std::uint64_t a, std::uint64_t b) {
    QPointF pa, pb;
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(a, &pa));
    ASSERT_TRUE(w->viewport()->NodeScreenPosition(b, &pb));
    QMouseEvent move(QEvent::MouseMove, ((pa + pb) / 2).toPoint(), Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QApplication::sendEvent(w->viewport(), &move);
  }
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

  v1::ReviewStatus Status() {
    v1::ReviewStatusRequest req;
    req.set_document(doc_);
    req.set_include_marks(true);
    auto r = client_->GetReviewStatus(req);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().ToString());
    return r.ok() ? *r : v1::ReviewStatus();
  }
  // The user's fresh marks as the server has them.
  std::vector<std::uint64_t> Fresh(const std::string& user) {
    const v1::ReviewStatus s = Status();
    for (const v1::UserReviewMarks& m : s.marks())
      if (m.user() == user) return {m.nodes().begin(), m.nodes().end()};
    return {};
  }
  void Mark(const std::string& user, std::uint64_t a, std::uint64_t b) {
    v1::ReviewRequest req;
    req.set_document(doc_);
    req.mutable_branch()->set_a(a);
    req.mutable_branch()->set_b(b);
    auto r = DesktopFixture::Client(user)->MarkReviewed(req);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
  }
  std::string Comment(const std::string& user, std::optional<std::uint64_t> node,
                      const std::string& text) {
    v1::AddCommentRequest req;
    req.set_document(doc_);
    req.set_text(text);
    if (node) req.set_node(*node);
    auto r = DesktopFixture::Client(user)->AddComment(req);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().ToString());
    return r.ok() ? r->id() : std::string();
  }
  void Remove(std::uint64_t node) {
    v1::ApplyCommandsRequest req;
    req.set_document(doc_);
    req.add_commands()->mutable_remove()->add_nodes(node);
    auto r = client_->ApplyCommands(req);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
  }

  std::string doc_;
  std::shared_ptr<client::Client> client_;
};

using Ids = std::vector<std::uint64_t>;

TEST_F(DesktopReviewTest, ReviewModeKeysMarkAndClearOnTheServer) {
  auto w = DesktopFixture::OpenWindow(doc_, "alice");
  QAction* mark = w->action(QStringLiteral("review.mark"));
  ASSERT_NE(mark, nullptr);
  EXPECT_FALSE(mark->isEnabled()) << "Space marks only in review mode";

  Key(w.get(), Qt::Key_R, Qt::ControlModifier);
  ASSERT_TRUE(w->viewport()->review_mode());
  EXPECT_TRUE(w->action(QStringLiteral("review.mode"))->isChecked());
  EXPECT_TRUE(mark->isEnabled());

  // The selection: two nodes.
  ClickNode(w.get(), 6);
  ClickNode(w.get(), 5, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().nodes.size() == 2; }));
  Key(w.get(), Qt::Key_Space);
  ASSERT_TRUE(WaitFor([&] { return Fresh("alice") == Ids{5, 6}; }));
  v1::ReviewStatus s = Status();
  ASSERT_EQ(s.users_size(), 1);
  EXPECT_EQ(s.users(0).user(), "alice");
  EXPECT_NEAR(s.users(0).coverage(), 2.0 / 12, 1e-9);
  // The status bar says so: 2 of 12 nodes.
  ASSERT_TRUE(WaitFor([&] {
    return w->review_status()->isVisible() &&
           w->review_status()->text() == QStringLiteral("reviewed: you 17%, team 17%, 0 stale");
  })) << w->review_status()->text().toStdString();

  // Nothing selected: the branch under the cursor (0-7-8-9).
  Key(w.get(), Qt::Key_Escape);
  ASSERT_TRUE(WaitFor([&] { return w->model()->selection().empty(); }));
  HoverLink(w.get(), 7, 8);
  Key(w.get(), Qt::Key_Space);
  ASSERT_TRUE(WaitFor([&] { return Fresh("alice") == Ids{0, 5, 6, 7, 8, 9}; }))
      << w->messages()->text().toStdString();
  ASSERT_TRUE(WaitFor([&] {
    return w->review_status()->text() == QStringLiteral("reviewed: you 50%, team 50%, 0 stale");
  })) << w->review_status()->text().toStdString();

  // Backspace clears the caller's marks there.
  HoverLink(w.get(), 8, 9);
  Key(w.get(), Qt::Key_Backspace);
  ASSERT_TRUE(WaitFor([&] { return Fresh("alice") == Ids{5, 6}; }));

  // An edit makes a mark stale: the view follows without a key.
  v1::ApplyCommandsRequest move;
  move.set_document(doc_);
  auto* op = move.add_commands()->mutable_move();
  op->add_nodes(6);
  op->mutable_translation()->set_y(0.25);
  ASSERT_TRUE(client_->ApplyCommands(move).ok());
  ASSERT_TRUE(WaitFor([&] {
    return w->review_status()->text() == QStringLiteral("reviewed: you 8%, team 8%, 1 stale");
  })) << w->review_status()->text().toStdString();

  // Out of review mode the keys do nothing and the coverage is not shown.
  Key(w.get(), Qt::Key_R, Qt::ControlModifier);
  EXPECT_FALSE(w->viewport()->review_mode());
  EXPECT_FALSE(mark->isEnabled());
  EXPECT_FALSE(w->review_status()->isVisible());
}

TEST_F(DesktopReviewTest, ReviewersInTheirColoursAndStaleMarksDashed) {
  Mark("alice", 0, 4);  // 0, 4, 5, 6
  Mark("bob", 7, 8);    // 0, 7, 8, 9
  // carol moves node 9: bob's mark on it goes stale.
  {
    v1::ApplyCommandsRequest move;
    move.set_document(doc_);
    auto* op = move.add_commands()->mutable_move();
    op->add_nodes(9);
    op->mutable_translation()->set_x(-0.2);
    ASSERT_TRUE(DesktopFixture::Client("carol")->ApplyCommands(move).ok());
  }
  auto w = DesktopFixture::OpenWindow(doc_, "alice");
  Viewport* v = w->viewport();
  // Not drawn until asked for.
  EXPECT_TRUE(v->review_shown().reviewers.empty());
  w->Trigger(QStringLiteral("review.show"));
  ASSERT_TRUE(v->show_review());
  ASSERT_FALSE(v->review_mode());
  ASSERT_TRUE(WaitFor([&] {
    v->update();
    return v->review_shown().reviewers.size() == 2;
  }));
  const Viewport::ReviewShown& shown = v->review_shown();
  // bob's first, the caller's last (drawn over the others').
  EXPECT_EQ(shown.reviewers[0].user, "bob");
  EXPECT_EQ(shown.reviewers[1].user, "alice");
  EXPECT_EQ(shown.reviewers[0].nodes, 3u);  // 0, 7, 8 (9 is stale)
  EXPECT_EQ(shown.reviewers[1].nodes, 4u);
  EXPECT_EQ(shown.reviewers[1].links, 3u);  // 0-4, 4-5, 5-6
  EXPECT_EQ(shown.stale, 1u);
  // The caller's colour is their presence colour (the People panel's).
  QColor presence;
  for (const client::PresenceInfo& p : w->model()->presence())
    if (p.user == "alice") presence = QColor(QString::fromStdString(p.color));
  ASSERT_TRUE(presence.isValid());
  EXPECT_EQ(shown.reviewers[1].color, presence);
  EXPECT_EQ(shown.reviewers[0].color, w->model()->UserColor("bob"));

  // Rendered: around node 5 (a joint of alice's) her colour, around 8 bob's;
  // the stale ring around 9, none around 3.
  auto near = [](QColor want) {
    return [want](QColor c) {
      return std::abs(c.red() - want.red()) < 40 && std::abs(c.green() - want.green()) < 40 &&
             std::abs(c.blue() - want.blue()) < 40;
    };
  };
  const QColor stale(214, 96, 0);
  QImage frame = v->Grab();
  QPointF p5, p8, p9, p3;
  ASSERT_TRUE(v->NodeScreenPosition(5, &p5));
  ASSERT_TRUE(v->NodeScreenPosition(8, &p8));
  ASSERT_TRUE(v->NodeScreenPosition(9, &p9));
  ASSERT_TRUE(v->NodeScreenPosition(3, &p3));
  EXPECT_GT(CountNear(frame, p5, 9, near(shown.reviewers[1].color)), 10) << "alice's node 5";
  EXPECT_GT(CountNear(frame, p8, 9, near(shown.reviewers[0].color)), 10) << "bob's node 8";
  EXPECT_GT(CountNear(frame, p9, 16, near(stale)), 6) << "the stale ring of node 9";
  if (shown.reviewers[0].color != shown.reviewers[1].color) {
    EXPECT_EQ(CountNear(frame, p3, 5, near(shown.reviewers[1].color)), 0) << "node 3 unreviewed";
  }

  // Hidden again: nothing drawn.
  w->Trigger(QStringLiteral("review.show"));
  v->Grab();
  EXPECT_TRUE(v->review_shown().reviewers.empty());
  EXPECT_LT(CountNear(v->Grab(), p9, 16, near(stale)), 3);
}

TEST_F(DesktopReviewTest, NextUnreviewedSelectsAndFramesTheBranch) {
  auto w = DesktopFixture::OpenWindow(doc_, "alice");
  // The branches in their stable order: 0-1 (0, 1, 2, 3), 0-4, 0-7, 0-10.
  Mark("alice", 0, 1);
  Key(w.get(), Qt::Key_N, Qt::ShiftModifier);
  auto selected = [&] {
    std::vector<std::uint64_t> v(w->model()->selection().nodes.begin(),
                                 w->model()->selection().nodes.end());
    std::sort(v.begin(), v.end());
    return v;
  };
  ASSERT_TRUE(WaitFor([&] {
    return selected() == Ids{4, 5, 6};
  })) << w->messages()->text().toStdString();
  EXPECT_TRUE(w->messages()->text().contains(QStringLiteral("branch 0-4")))
      << w->messages()->text().toStdString();
  // Framed: the three nodes on screen, filling a good part of it.
  auto framed = [&](const Ids& ids) {
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (std::uint64_t id : ids) {
      QPointF p;
      if (!w->viewport()->NodeScreenPosition(id, &p)) return false;
      if (!QRectF(QPointF(0, 0), QSizeF(w->viewport()->size())).contains(p)) return false;
      x0 = std::min(x0, p.x());
      y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x());
      y1 = std::max(y1, p.y());
    }
    return std::max((x1 - x0) / w->viewport()->width(), (y1 - y0) / w->viewport()->height()) > 0.5;
  };
  EXPECT_TRUE(framed({4, 5, 6}));

  // The team's: bob reviewed 0-4, so the first branch nobody reviewed is 0-7.
  Mark("bob", 0, 4);
  Key(w.get(), Qt::Key_N, Qt::AltModifier);
  ASSERT_TRUE(WaitFor([&] {
    return selected() == Ids{7, 8, 9};
  })) << w->messages()->text().toStdString();
  EXPECT_TRUE(framed({7, 8, 9}));
  // The selection is the server's.
  v1::SelectionHistoryRequest req;
  req.set_document(doc_);
  auto sel = DesktopFixture::Client("alice")->GetSelection(req);
  ASSERT_TRUE(sel.ok());
  std::set<std::uint64_t> server(sel->nodes().begin(), sel->nodes().end());
  EXPECT_EQ(server, (std::set<std::uint64_t>{7, 8, 9}));

  // Everything reviewed: said so, the selection stays.
  v1::ReviewRequest all;
  all.set_document(doc_);
  all.set_all(true);
  ASSERT_TRUE(DesktopFixture::Client("alice")->MarkReviewed(all).ok());
  Key(w.get(), Qt::Key_N, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] {
    return w->messages()->text().contains(QStringLiteral("fresh review mark of yours"));
  })) << w->messages()->text().toStdString();
  EXPECT_EQ(selected(), (Ids{7, 8, 9}));
}

TEST_F(DesktopReviewTest, CommentThreadsNestRepliesAndShowWhoResolved) {
  const std::string root = Comment("alice", 3, "is this the tip?");
  auto w = DesktopFixture::OpenWindow(doc_, "bob");
  CommentsPanel* panel = w->comments();
  ASSERT_TRUE(WaitFor([&] { return panel->Item(QString::fromStdString(root)) != nullptr; }));

  // Bob replies from the panel: the reply joins the thread, nested.
  panel->Reply(QString::fromStdString(root), QStringLiteral("yes, the leaf"));
  std::string reply;
  ASSERT_TRUE(WaitFor([&] {
    v1::ListCommentsRequest req;
    req.set_document(doc_);
    auto r = client_->ListComments(req);
    if (!r.ok()) return false;
    for (const v1::Comment& c : r->comments())
      if (c.text() == "yes, the leaf") {
        EXPECT_EQ(c.reply_to(), root);
        EXPECT_EQ(c.author(), "bob");
        reply = c.id();
      }
    return !reply.empty();
  }));
  ASSERT_TRUE(WaitFor([&] { return panel->Item(QString::fromStdString(reply)) != nullptr; }));
  QTreeWidgetItem* head = panel->Item(QString::fromStdString(root));
  QTreeWidgetItem* child = panel->Item(QString::fromStdString(reply));
  ASSERT_NE(head, nullptr);
  EXPECT_EQ(child->parent(), head) << "the reply sits under its thread's first comment";
  EXPECT_EQ(head->parent(), nullptr);
  EXPECT_EQ(child->text(CommentsPanel::kText), QStringLiteral("yes, the leaf"));
  EXPECT_EQ(head->text(CommentsPanel::kOn), QStringLiteral("node 3"));

  // Author filter (the server's): alice's only.
  panel->SetFilter(QStringLiteral("alice"), CommentsPanel::StateFilter::kOpen,
                   CommentsPanel::AnchorFilter::kAny);
  ASSERT_TRUE(WaitFor([&] { return panel->Item(QString::fromStdString(reply)) == nullptr; }));
  EXPECT_NE(panel->Item(QString::fromStdString(root)), nullptr);
  // Anchor filter: none on the document.
  panel->SetFilter(QString(), CommentsPanel::StateFilter::kOpen,
                   CommentsPanel::AnchorFilter::kDocument);
  ASSERT_TRUE(WaitFor([&] { return panel->tree()->topLevelItemCount() == 0; }));

  // alice resolves her comment: "Open" drops the thread, "Resolved" shows it
  // with who resolved it.
  panel->SetFilter(QString(), CommentsPanel::StateFilter::kOpen, CommentsPanel::AnchorFilter::kAny);
  {
    v1::ResolveCommentRequest req;
    req.set_document(doc_);
    req.set_comment(root);
    req.set_resolved(true);
    ASSERT_TRUE(DesktopFixture::Client("alice")->ResolveComment(req).ok());
  }
  ASSERT_TRUE(WaitFor([&] { return panel->tree()->topLevelItemCount() == 0; }));
  panel->SetFilter(QString(), CommentsPanel::StateFilter::kResolved,
                   CommentsPanel::AnchorFilter::kAny);
  ASSERT_TRUE(WaitFor([&] {
    QTreeWidgetItem* item = panel->Item(QString::fromStdString(root));
    return item && CommentsPanel::StateText(item).startsWith(QStringLiteral("resolved by alice")) &&
           item->text(CommentsPanel::kText).contains(QStringLiteral("\nresolved by alice"));
  }));
  EXPECT_EQ(panel->Item(QString::fromStdString(reply))->parent(),
            panel->Item(QString::fromStdString(root)));
}

TEST_F(DesktopReviewTest, OrphanedCommentShowsItsMarker) {
  const std::string id = Comment("alice", 6, "this leaf looks spurious");
  auto w = DesktopFixture::OpenWindow(doc_);
  CommentsPanel* panel = w->comments();
  const QString qid = QString::fromStdString(id);
  ASSERT_TRUE(WaitFor([&] { return panel->Item(qid) != nullptr; }));
  EXPECT_EQ(CommentsPanel::StateText(panel->Item(qid)), QStringLiteral("open"));
  EXPECT_TRUE(panel->Item(qid)->icon(CommentsPanel::kOn).isNull());

  Remove(6);
  ASSERT_TRUE(WaitFor([&] {
    QTreeWidgetItem* item = panel->Item(qid);
    return item && CommentsPanel::StateText(item) == QStringLiteral("orphaned: its node is gone");
  })) << CommentsPanel::StateText(panel->Item(qid)).toStdString();
  QTreeWidgetItem* item = panel->Item(qid);
  EXPECT_EQ(item->text(CommentsPanel::kText),
            QStringLiteral("this leaf looks spurious\norphaned: its node is gone"));
  EXPECT_FALSE(item->icon(CommentsPanel::kOn).isNull()) << "the orphan marker";
  EXPECT_EQ(item->text(CommentsPanel::kOn), QStringLiteral("node 6 (gone)"));
  // The orphaned filter lists it; "on the document" does not.
  panel->SetFilter(QString(), CommentsPanel::StateFilter::kAll,
                   CommentsPanel::AnchorFilter::kOrphaned);
  ASSERT_TRUE(WaitFor([&] { return panel->tree()->topLevelItemCount() == 1; }));
  EXPECT_NE(panel->Item(qid), nullptr);
  panel->SetFilter(QString(), CommentsPanel::StateFilter::kAll,
                   CommentsPanel::AnchorFilter::kDocument);
  ASSERT_TRUE(WaitFor([&] { return panel->Item(qid) == nullptr; }));
}

TEST_F(DesktopReviewTest, MembersDialogSharesWithAViewer) {
  // The documents of these tests belong to the default user, "local".
  auto w = DesktopFixture::OpenWindow(doc_);
  w->Trigger(QStringLiteral("document.members"));
  auto* d = WaitForDialog<MembersDialog>(w.get(), QStringLiteral("dialog.members"));
  ASSERT_NE(d, nullptr);
  ASSERT_TRUE(WaitFor([&] { return d->loaded(); }));
  EXPECT_TRUE(d->is_owner());
  EXPECT_TRUE(d->add_button()->isVisible());
  EXPECT_EQ(d->table()->rowCount(), 1);
  EXPECT_EQ(d->table()->item(0, 1)->text(), QStringLiteral("owner"));

  auto shares = [&] {
    v1::GetDocumentRequest req;
    req.set_id(doc_);
    auto r = client_->GetDocument(req);
    EXPECT_TRUE(r.ok());
    std::map<std::string, std::string> out;
    if (r.ok())
      for (const v1::DocumentShare& s : r->document().shares()) out[s.user()] = s.role();
    return out;
  };
  d->user_edit()->setText(QStringLiteral("carol"));
  d->role_box()->setCurrentText(QStringLiteral("viewer"));
  QTest::mouseClick(d->add_button(), Qt::LeftButton);
  ASSERT_TRUE(WaitFor([&] { return d->shares_answered() == 1; }));
  EXPECT_EQ(shares(), (std::map<std::string, std::string>{{"carol", "viewer"}}))
      << d->status()->text().toStdString();
  ASSERT_EQ(d->table()->rowCount(), 2);
  EXPECT_EQ(d->table()->item(1, 0)->text(), QStringLiteral("carol"));

  // Changed to editor in place, then removed.
  auto* role = d->findChild<QComboBox*>(QStringLiteral("members.role.carol"));
  ASSERT_NE(role, nullptr);
  role->setCurrentText(QStringLiteral("editor"));
  ASSERT_TRUE(WaitFor([&] { return d->shares_answered() == 2; }));
  EXPECT_EQ(shares(), (std::map<std::string, std::string>{{"carol", "editor"}}));
  auto* remove = d->findChild<QPushButton*>(QStringLiteral("members.remove.carol"));
  ASSERT_NE(remove, nullptr);
  QTest::mouseClick(remove, Qt::LeftButton);
  ASSERT_TRUE(WaitFor([&] { return d->shares_answered() == 3; }));
  EXPECT_TRUE(shares().empty());

  // A refusal is readable: the owner cannot be given a role.
  d->Share(QStringLiteral("local"), QStringLiteral("viewer"));
  ASSERT_TRUE(WaitFor([&] { return d->shares_answered() == 4; }));
  EXPECT_TRUE(d->status()->text().contains(QStringLiteral("BAD_ROLE")))
      << d->status()->text().toStdString();
  d->close();

  // Anyone else sees it read-only.
  auto bob = DesktopFixture::OpenWindow(doc_, "bob");
  bob->Trigger(QStringLiteral("document.members"));
  auto* b = WaitForDialog<MembersDialog>(bob.get(), QStringLiteral("dialog.members"));
  ASSERT_NE(b, nullptr);
  ASSERT_TRUE(WaitFor([&] { return b->loaded(); }));
  EXPECT_FALSE(b->is_owner());
  EXPECT_FALSE(b->add_button()->isVisible());
  EXPECT_TRUE(b->note()->text().contains(QStringLiteral("Only the owner, local,")))
      << b->note()->text().toStdString();
}

}  // namespace
}  // namespace skeletonlab::desktop::testing
