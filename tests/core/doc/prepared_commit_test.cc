// The two halves of a commit (PrepareCommit / PrepareUndo / PrepareRedo, then
// Execute): preparing changes nothing, what it describes is what Execute does,
// and a prepared commit that is dropped (its store write failed) leaves the
// document exactly as it was. Also: a command interrupted by its caller's
// check stops with that check's status and changes nothing.
#include <gtest/gtest.h>

#include "doc_test_edits.h"
#include "skeletonlab/doc/batch.h"
#include "skeletonlab/doc/document.h"
#include "skeletonlab/interrupt.h"
#include "skeletonlab/ops/smooth.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

constexpr NodeId N(std::uint64_t v) { return NodeId{v}; }

TEST(PreparedCommitTest, PreparingChangesNothingAndExecuteDoesWhatItSays) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  const Skeleton before = doc.skeleton();
  const HistoryData history = doc.ExportHistory();

  Edit move = MoveEdit(doc.skeleton(), N(2), Vec3(0, 0, 1));
  StatusOr<PreparedCommit> p = doc.PrepareCommit("alice", move, "move");
  ASSERT_OK(p);
  EXPECT_EQ(p->base_revision, 1u);
  EXPECT_EQ(p->revision, 2u);
  EXPECT_EQ(p->undo.kind, StackEffect::Kind::kPush);
  EXPECT_EQ(p->undo.step.revision, 2u);
  EXPECT_TRUE(p->undo.step.edit.empty()) << "a push carries the commit's edit, not a copy";
  EXPECT_EQ(p->redo.kind, StackEffect::Kind::kNone);
  // Nothing changed by preparing (and a prepared commit may simply be dropped).
  EXPECT_EQ(doc.skeleton(), before);
  EXPECT_EQ(doc.revision(), 1u);
  EXPECT_EQ(doc.ExportHistory(), history);

  EXPECT_EQ(doc.Execute(std::move(p).value()), 2u);
  EXPECT_EQ(doc.skeleton().Get(N(2)).position, Vec3(2, 0, 1));
  ASSERT_EQ(doc.History("alice")->undo.size(), 2u);
  EXPECT_EQ(doc.History("alice")->undo.back().edit, move);
}

TEST(PreparedCommitTest, UndoAndRedoDescribeTheirStackEffects) {
  Document doc(MakeChain(4));
  Edit move = MoveEdit(doc.skeleton(), N(3), Vec3(1, 0, 0));
  ASSERT_OK(doc.Commit("bob", move, "move"));
  StatusOr<PreparedCommit> undo = doc.PrepareUndo("bob");
  ASSERT_OK(undo);
  EXPECT_EQ(undo->kind, PreparedCommit::Kind::kUndo);
  EXPECT_EQ(undo->undo.kind, StackEffect::Kind::kPop);
  EXPECT_EQ(undo->redo.kind, StackEffect::Kind::kPush);
  EXPECT_EQ(undo->step_revision, 1u);
  EXPECT_EQ(undo->op, "move");
  EXPECT_EQ(undo->edit, Inverse(move));
  EXPECT_EQ(doc.revision(), 1u);
  doc.Execute(std::move(undo).value());
  EXPECT_EQ(doc.skeleton().Get(N(3)).position, Vec3(3, 0, 0));
  StatusOr<PreparedCommit> redo = doc.PrepareRedo("bob");
  ASSERT_OK(redo);
  EXPECT_EQ(redo->undo.kind, StackEffect::Kind::kPush);
  EXPECT_EQ(redo->redo.kind, StackEffect::Kind::kPop);
  doc.Execute(std::move(redo).value());
  EXPECT_EQ(doc.skeleton().Get(N(3)).position, Vec3(4, 0, 0));
  EXPECT_EQ(doc.revision(), 3u);
}

TEST(PreparedCommitTest, AMergeReplacesTheTopStepAndAReturnToTheStartPopsIt) {
  Document doc(MakeChain(4));
  ASSERT_OK(doc.Commit("carol", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  StatusOr<PreparedCommit> more =
      doc.PrepareCommit("carol", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag");
  ASSERT_OK(more);
  EXPECT_TRUE(more->merge);
  EXPECT_EQ(more->undo.kind, StackEffect::Kind::kReplaceTop);
  EXPECT_EQ(more->undo.step.edit, MoveEdit(MakeChain(4), N(2), Vec3(0, 2, 0)));
  StatusOr<PreparedCommit> back =
      doc.PrepareCommit("carol", MoveEdit(doc.skeleton(), N(2), Vec3(0, -1, 0)), "move", "drag");
  ASSERT_OK(back);
  EXPECT_EQ(back->undo.kind, StackEffect::Kind::kPop);
  doc.Execute(std::move(back).value());
  EXPECT_FALSE(doc.CanUndo("carol"));
}

TEST(PreparedCommitTest, RefusalsAreTheOneStepCallsOnes) {
  Document doc(MakeChain(3));
  EXPECT_EQ(ToStatus(doc.PrepareUndo("dave")).reason(), "NOTHING_TO_UNDO");
  Edit stale = MoveEdit(MakeChain(3), N(1), Vec3(0, 1, 0));
  ASSERT_OK(doc.Commit("dave", stale, "move"));
  EXPECT_EQ(ToStatus(doc.PrepareCommit("erin", stale, "move")).reason(), "STALE");
  EXPECT_EQ(ToStatus(doc.PrepareCommit("", Edit{}, "move")).reason(), "EMPTY_USER");
}

TEST(HistoryBudgetTest, OldStepsLeaveMemoryAndTheTopStaysUntilReloaded) {
  DocumentOptions options;
  options.max_history_bytes = 1;  // everything but the tops leaves memory
  Document doc(MakeChain(6), 0, options);
  std::vector<Edit> edits;
  for (std::uint64_t i = 1; i <= 4; ++i) {
    edits.push_back(MoveEdit(doc.skeleton(), N(i), Vec3(0, 1, 0)));
    ASSERT_OK(doc.Commit("alice", edits.back(), "move"));
  }
  const UserHistory* h = doc.History("alice");
  ASSERT_EQ(h->undo.size(), 4u);
  EXPECT_FALSE(h->undo.back().evicted);
  for (std::size_t i = 0; i + 1 < h->undo.size(); ++i) {
    EXPECT_TRUE(h->undo[i].evicted) << i;
    EXPECT_TRUE(h->undo[i].edit.empty()) << i;
  }
  EXPECT_EQ(doc.HistoryBytes(), EditBytes(edits.back()));
  ASSERT_OK(doc.Undo("alice"));
  // The next step down is out of memory: refused until its edit comes back.
  EXPECT_TRUE(doc.TopStepEvicted("alice", 0));
  EXPECT_EQ(ToStatus(doc.PrepareUndo("alice")).reason(), "STEP_NOT_LOADED");
  ASSERT_OK(doc.ReloadTopStep("alice", 0, edits[2]));
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_EQ(doc.skeleton().Get(N(3)).position, Vec3(3, 0, 0));
  EXPECT_EQ(doc.skeleton().Get(N(4)).position, Vec3(4, 0, 0));
  EXPECT_EQ(doc.ReloadTopStep("alice", 1, Edit{}).reason(), "BAD_HISTORY");
}

TEST(HistoryBudgetTest, ANewBudgetAppliesAtOnce) {
  Document doc(MakeChain(6));
  for (std::uint64_t i = 1; i <= 3; ++i)
    ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(i), Vec3(0, 0, 1)), "move"));
  EXPECT_FALSE(doc.History("bob")->undo.front().evicted) << "no budget: everything stays";
  doc.SetMaxHistoryBytes(1);
  EXPECT_TRUE(doc.History("bob")->undo.front().evicted);
  EXPECT_FALSE(doc.History("bob")->undo.back().evicted);
}

TEST(InterruptTest, AnInterruptedCommandStopsWithTheChecksStatus) {
  Skeleton s = MakeChain(2000);
  const Skeleton before = s;
  int checks = 0;
  BatchCommand smooth = [](const Skeleton& k) {
    ops::SmoothParams p;
    p.iterations = 10000;
    return ops::Smooth(k, p);
  };
  InterruptScope scope([&checks]() -> Status {
    if (++checks < 3) return Status::Ok();
    return Status::Cancelled("stop here").WithReason("CANCELLED");
  });
  StatusOr<OpResult> r = RunCommand(smooth, s);
  EXPECT_CODE(r.status(), kCancelled);
  EXPECT_EQ(r.status().message(), "stop here");
  EXPECT_EQ(checks, 3);
  EXPECT_EQ(s, before);
}

TEST(InterruptTest, NoScopeNoCost) {
  // Without a scope polls do nothing: the operation runs to its end.
  Skeleton s = MakeChain(50);
  ops::SmoothParams p;
  p.iterations = 3;
  EXPECT_OK(ops::Smooth(s, p));
}

}  // namespace
}  // namespace skeletonlab
