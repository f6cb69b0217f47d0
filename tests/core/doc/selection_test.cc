#include "skeletonlab/doc/selection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "doc_test_edits.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Ids = std::vector<NodeId>;

constexpr NodeId N(std::uint64_t v) { return NodeId{v}; }

SelectionRequest ByIds(SelectMode mode, Ids ids) {
  SelectionRequest r;
  r.mode = mode;
  r.target = SelectTarget::kNodes;
  r.nodes = std::move(ids);
  return r;
}

SelectionRequest ByTarget(SelectMode mode, SelectTarget target, std::vector<Link> branches = {}) {
  SelectionRequest r;
  r.mode = mode;
  r.target = target;
  r.branches = std::move(branches);
  return r;
}

SelectionRequest ByKind(SelectMode mode, SelectKind kind) {
  SelectionRequest r;
  r.mode = mode;
  r.target = SelectTarget::kKind;
  r.kind = kind;
  return r;
}

TEST(SelectionTest, ModesOnNodeIds) {
  Skeleton s = MakeChain(8);
  Selection sel;
  StatusOr<SelectionStep> step = sel.Apply(s, ByIds(SelectMode::kReplace, {N(1), N(2), N(3)}));
  ASSERT_OK(step);
  EXPECT_EQ(step->added_nodes, (Ids{N(1), N(2), N(3)}));
  EXPECT_TRUE(step->removed_nodes.empty());

  step = sel.Apply(s, ByIds(SelectMode::kAdd, {N(3), N(4)}));
  EXPECT_EQ(step->added_nodes, (Ids{N(4)}));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(1), N(2), N(3), N(4)}));

  step = sel.Apply(s, ByIds(SelectMode::kRemove, {N(1), N(7)}));
  EXPECT_EQ(step->removed_nodes, (Ids{N(1)}));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(2), N(3), N(4)}));

  step = sel.Apply(s, ByIds(SelectMode::kToggle, {N(2), N(5), N(5)}));
  EXPECT_EQ(step->added_nodes, (Ids{N(5)}));
  EXPECT_EQ(step->removed_nodes, (Ids{N(2)}));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(3), N(4), N(5)}));

  step = sel.Apply(s, ByIds(SelectMode::kReplace, {N(5), N(6)}));
  EXPECT_EQ(step->added_nodes, (Ids{N(6)}));
  EXPECT_EQ(step->removed_nodes, (Ids{N(3), N(4)}));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(5), N(6)}));
}

TEST(SelectionTest, UnknownIdsAreNotFoundAndChangeNothing) {
  Skeleton s = MakeChain(4);
  Selection sel;
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kReplace, {N(1)})));
  Status st = ToStatus(sel.Apply(s, ByIds(SelectMode::kAdd, {N(2), N(40), N(9), N(40)})));
  EXPECT_CODE(st, kNotFound);
  EXPECT_EQ(st.reason(), "UNKNOWN_NODE");
  EXPECT_THAT(st.nodes(), ElementsAre(N(9), N(40)));
  EXPECT_THAT(st.message(), HasSubstr("9, 40"));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(1)}));

  st = ToStatus(
      sel.Apply(s, ByTarget(SelectMode::kAdd, SelectTarget::kBranches, {MakeLink(N(0), N(2))})));
  EXPECT_CODE(st, kNotFound);
  EXPECT_EQ(st.reason(), "UNKNOWN_BRANCH");
  EXPECT_THAT(st.nodes(), ElementsAre(N(0), N(2)));
  EXPECT_EQ(sel.BranchCount(), 0u);
  // Only the successful request is a step.
  ASSERT_OK(sel.Undo(s));
  EXPECT_FALSE(sel.CanUndo());
}

TEST(SelectionTest, NodesOfABranch) {
  Skeleton s = MakeStar(3, 3);  // arms 0-1-2-3, 0-4-5-6, 0-7-8-9
  Selection sel;
  // Any link names the branch.
  ASSERT_OK(sel.Apply(
      s, ByTarget(SelectMode::kReplace, SelectTarget::kBranchNodes, {MakeLink(N(5), N(6))})));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(0), N(4), N(5), N(6)}));
  ASSERT_OK(
      sel.Apply(s, ByTarget(SelectMode::kAdd, SelectTarget::kBranchNodes, {MakeLink(N(2), N(1))})));
  EXPECT_EQ(sel.NodeCount(), 7u);
}

TEST(SelectionTest, NodesByKind) {
  Skeleton s = MakeHuman();
  Selection sel;
  ASSERT_OK(sel.Apply(s, ByKind(SelectMode::kReplace, SelectKind::kArticulation)));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(4), N(7), N(12), N(15)}));
  ASSERT_OK(sel.Apply(s, ByKind(SelectMode::kReplace, SelectKind::kBranching)));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(2), N(10)}));
  ASSERT_OK(sel.Apply(s, ByKind(SelectMode::kReplace, SelectKind::kLeaf)));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(0), N(5), N(8), N(13), N(16)}));
  ASSERT_OK(sel.Apply(s, ByKind(SelectMode::kReplace, SelectKind::kJoint)));
  KindCounts k = CountKinds(s);
  EXPECT_EQ(sel.NodeCount(), k.joint);
  EXPECT_TRUE(sel.ContainsNode(N(4)));  // articulations are joints too

  Skeleton isolated = Build({{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}, {2, 2, 0, 0, 1}}, {{0, 1}});
  ASSERT_OK(sel.Apply(isolated, ByKind(SelectMode::kReplace, SelectKind::kIsolated)));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(2)}));
}

TEST(SelectionTest, AllAndNone) {
  Skeleton s = MakeLasso();
  Selection sel;
  ASSERT_OK(sel.Apply(s, ByTarget(SelectMode::kReplace, SelectTarget::kAllNodes)));
  EXPECT_EQ(sel.NodeCount(), s.NodeCount());
  ASSERT_OK(sel.Apply(s, ByTarget(SelectMode::kReplace, SelectTarget::kAllBranches)));
  EXPECT_EQ(sel.BranchCount(), CountBranches(s).total());
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kRemove, {N(0), N(1)})));
  ASSERT_OK(sel.Apply(s, ByTarget(SelectMode::kToggle, SelectTarget::kAllNodes)));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(0), N(1)}));
  StatusOr<SelectionStep> none = sel.Apply(s, ByTarget(SelectMode::kReplace, SelectTarget::kNone));
  ASSERT_OK(none);
  EXPECT_EQ(none->removed_nodes, (Ids{N(0), N(1)}));
  EXPECT_EQ(none->removed_branches.size(), 2u);
  EXPECT_TRUE(sel.empty());
  // One undo brings both sets back.
  ASSERT_OK(sel.Undo(s));
  EXPECT_EQ(sel.NodeCount(), 2u);
  EXPECT_EQ(sel.BranchCount(), 2u);
}

TEST(SelectionTest, BranchesAreNamedByAnyOfTheirLinks) {
  Skeleton s = MakeStar(3, 3);
  Selection sel;
  StatusOr<SelectionStep> step =
      sel.Apply(s, ByTarget(SelectMode::kAdd, SelectTarget::kBranches, {MakeLink(N(5), N(6))}));
  ASSERT_OK(step);
  EXPECT_THAT(step->added_branches, ElementsAre(MakeLink(N(0), N(4))));  // the reference
  // Adding the same branch by another link changes nothing (and is no step).
  step = sel.Apply(s, ByTarget(SelectMode::kAdd, SelectTarget::kBranches, {MakeLink(N(4), N(5))}));
  EXPECT_TRUE(step->empty());
  // Toggling it by yet another link removes it.
  step =
      sel.Apply(s, ByTarget(SelectMode::kToggle, SelectTarget::kBranches, {MakeLink(N(6), N(5))}));
  EXPECT_THAT(step->removed_branches, ElementsAre(MakeLink(N(0), N(4))));
  EXPECT_EQ(sel.BranchCount(), 0u);
  // Replace keeps what is requested and drops the rest.
  ASSERT_OK(sel.Apply(s, ByTarget(SelectMode::kAdd, SelectTarget::kBranches,
                                  {MakeLink(N(0), N(1)), MakeLink(N(0), N(4))})));
  step = sel.Apply(s, ByTarget(SelectMode::kReplace, SelectTarget::kBranches,
                               {MakeLink(N(2), N(3)), MakeLink(N(8), N(9))}));
  EXPECT_THAT(step->added_branches, ElementsAre(MakeLink(N(0), N(7))));
  EXPECT_THAT(step->removed_branches, ElementsAre(MakeLink(N(0), N(4))));
  EXPECT_THAT(sel.SortedBranches(), ElementsAre(MakeLink(N(0), N(1)), MakeLink(N(0), N(7))));
}

TEST(SelectionTest, UndoRedoAndRedoClearedByANewStep) {
  Skeleton s = MakeChain(6);
  Selection sel;
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kReplace, {N(1)})));
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kAdd, {N(2)})));
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kReplace, {N(5)})));
  StatusOr<SelectionStep> u = sel.Undo(s);
  ASSERT_OK(u);
  EXPECT_EQ(u->added_nodes, (Ids{N(1), N(2)}));
  EXPECT_EQ(u->removed_nodes, (Ids{N(5)}));
  ASSERT_OK(sel.Undo(s));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(1)}));
  ASSERT_OK(sel.Redo(s));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(1), N(2)}));
  EXPECT_TRUE(sel.CanRedo());
  // An empty change is not a step and keeps the redo.
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kAdd, {N(1)})));
  EXPECT_TRUE(sel.CanRedo());
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kAdd, {N(3)})));
  EXPECT_FALSE(sel.CanRedo());
  Status st = ToStatus(sel.Redo(s));
  EXPECT_CODE(st, kFailedPrecondition);
  EXPECT_EQ(st.reason(), "NOTHING_TO_REDO");
}

TEST(SelectionTest, PruneDropsRemovedNodesAndLinks) {
  Skeleton s = MakeChain(6);
  Selection sel;
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kReplace, {N(4), N(5)})));
  ASSERT_OK(sel.Apply(
      s, ByTarget(SelectMode::kReplace, SelectTarget::kBranches, {MakeLink(N(0), N(1))})));
  Edit remove = RemoveNodeEdit(s, N(5));
  sel.Prune(remove);
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(4)}));
  EXPECT_EQ(sel.BranchCount(), 1u);
  Skeleton after = Applied(s, remove);
  Edit remove0 = RemoveNodeEdit(after, N(0));  // removes link 0-1, the stored reference
  sel.Prune(remove0);
  EXPECT_EQ(sel.BranchCount(), 0u);
  Skeleton after2 = Applied(after, remove0);
  // Undoing the node selection step cannot bring node 5 back.
  ASSERT_OK(sel.Undo(after2));  // the branch step: its link is gone, nothing to restore
  StatusOr<SelectionStep> u = sel.Undo(after2);
  ASSERT_OK(u);
  EXPECT_EQ(u->removed_nodes, (Ids{N(4)}));
  ASSERT_OK(sel.Redo(after2));
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(4)}));
}

TEST(SelectionTest, StacksAreCapped) {
  Skeleton s = MakeChain(10);
  Selection sel(2);
  for (std::uint64_t i = 0; i < 5; ++i) ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kAdd, {N(i)})));
  ASSERT_OK(sel.Undo(s));
  ASSERT_OK(sel.Undo(s));
  EXPECT_CODE(sel.Undo(s), kFailedPrecondition);
  EXPECT_EQ(sel.SortedNodes(), (Ids{N(0), N(1), N(2)}));
}

TEST(SelectionTest, DataRoundTripDropsWhatIsGone) {
  Skeleton s = MakeChain(6);
  Selection sel;
  ASSERT_OK(sel.Apply(s, ByIds(SelectMode::kReplace, {N(2), N(5)})));
  ASSERT_OK(sel.Apply(s, ByTarget(SelectMode::kAdd, SelectTarget::kAllBranches)));
  SelectionData data = sel.ToData();
  EXPECT_EQ(Selection::FromData(s, data).ToData(), data);
  ASSERT_THAT(data.branches, ElementsAre(MakeLink(N(0), N(1))));
  Skeleton without5 = Applied(s, RemoveNodeEdit(s, N(5)));
  Selection back = Selection::FromData(without5, data);
  EXPECT_EQ(back.SortedNodes(), (Ids{N(2)}));
  EXPECT_EQ(back.BranchCount(), 1u);  // link 0-1 still names the chain
  Skeleton without0 = Applied(without5, RemoveNodeEdit(without5, N(0)));
  EXPECT_EQ(Selection::FromData(without0, data).BranchCount(), 0u);
  EXPECT_EQ(back.ToData().undo, data.undo);  // the stacks are kept as they were
}

}  // namespace
}  // namespace skeletonlab
