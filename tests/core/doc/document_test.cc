#include "skeletonlab/doc/document.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "doc_test_edits.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/graph/validate.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr NodeId N(std::uint64_t v) { return NodeId{v}; }

TEST(DocumentTest, CommitAppliesTheEditAsTheNextRevision) {
  Document doc(MakeChain(5));
  Edit move = MoveEdit(doc.skeleton(), N(3), Vec3(0, 1, 0));
  StatusOr<std::uint64_t> r = doc.Commit("alice", move, "move");
  ASSERT_OK(r);
  EXPECT_EQ(*r, 1u);
  EXPECT_EQ(doc.revision(), 1u);
  EXPECT_EQ(doc.skeleton().Get(N(3)).position, Vec3(3, 1, 0));
  const UserHistory* h = doc.History("alice");
  ASSERT_NE(h, nullptr);
  ASSERT_EQ(h->undo.size(), 1u);
  EXPECT_EQ(h->undo.back().edit, move);
  EXPECT_EQ(h->undo.back().revision, 1u);
  EXPECT_EQ(h->undo.back().op, "move");
  EXPECT_TRUE(h->redo.empty());
  EXPECT_EQ(doc.History("bob"), nullptr);
  EXPECT_EQ(doc.LastChangeOf(N(3)), (LastChange{"alice", 1}));
  EXPECT_EQ(doc.LastChangeOf(N(2)), std::nullopt);
}

TEST(DocumentTest, StartsAtTheGivenRevision) {
  Document doc(MakeChain(3), 41);
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 0, 1)), "move"));
  EXPECT_EQ(doc.revision(), 42u);
}

TEST(DocumentTest, RefusedCommitChangesNothing) {
  Document doc(MakeChain(4));
  Edit move = MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0));
  ASSERT_OK(doc.Commit("alice", move, "move"));
  Skeleton before = doc.skeleton();
  HistoryData history = doc.ExportHistory();
  Status again = ToStatus(doc.Commit("bob", move, "move"));  // node 1 no longer holds `before`
  EXPECT_CODE(again, kFailedPrecondition);
  EXPECT_EQ(again.reason(), "STALE");
  EXPECT_EQ(doc.revision(), 1u);
  EXPECT_TRUE(doc.skeleton() == before);
  EXPECT_EQ(doc.ExportHistory(), history);
  EXPECT_EQ(doc.History("bob"), nullptr);
}

TEST(DocumentTest, EmptyEditIsARevisionWithoutAnUndoStep) {
  Document doc(MakeChain(3));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Undo("alice"));
  ASSERT_TRUE(doc.CanRedo("alice"));
  StatusOr<std::uint64_t> r = doc.Commit("alice", Edit(), "remove-spurious");
  ASSERT_OK(r);
  EXPECT_EQ(*r, 3u);
  EXPECT_TRUE(doc.CanRedo("alice"));  // nothing was edited: the redo stays
  EXPECT_FALSE(doc.CanUndo("alice"));
}

TEST(DocumentTest, RefusesAnEmptyUserName) {
  Document doc(MakeChain(3));
  EXPECT_CODE(doc.Commit("", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"),
              kInvalidArgument);
  EXPECT_CODE(doc.Undo(""), kInvalidArgument);
  EXPECT_CODE(doc.Select("", SelectionRequest{}), kInvalidArgument);
  EXPECT_EQ(doc.revision(), 0u);
}

TEST(DocumentTest, CheckRevisionIsAbortedWhenStale) {
  Document doc(MakeChain(3));
  EXPECT_OK(doc.CheckRevision(0));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  Status st = doc.CheckRevision(0);
  EXPECT_CODE(st, kAborted);
  EXPECT_EQ(st.reason(), "STALE_REVISION");
  EXPECT_OK(doc.CheckRevision(1));
}

TEST(DocumentTest, NothingToUndoOrRedo) {
  Document doc(MakeChain(3));
  Status u = ToStatus(doc.Undo("alice"));
  EXPECT_CODE(u, kFailedPrecondition);
  EXPECT_EQ(u.reason(), "NOTHING_TO_UNDO");
  Status r = ToStatus(doc.Redo("alice"));
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.reason(), "NOTHING_TO_REDO");
  EXPECT_EQ(doc.revision(), 0u);
}

// Every kind of edit, on every hand-made skeleton where it applies: commit,
// undo restores the original exactly, redo restores the edited state.
TEST(DocumentTest, UndoAndRedoOfEveryKindOfEdit) {
  using Maker = std::function<std::optional<Edit>(const Skeleton&)>;
  auto first_of_degree = [](const Skeleton& s, std::size_t degree) -> std::optional<NodeId> {
    for (NodeId id : s.SortedIds())
      if (s.Degree(id) == degree) return id;
    return std::nullopt;
  };
  std::vector<std::pair<std::string, Maker>> makers = {
      {"move", [](const Skeleton& s) { return MoveEdit(s, s.SortedIds()[0], Vec3(0.5, -1, 2)); }},
      {"set-radius", [](const Skeleton& s) { return SetRadiusEdit(s, s.SortedIds().back(), 3.5); }},
      {"add-node",
       [](const Skeleton& s) { return AddLeafEdit(s, s.SortedIds()[0], Vec3(0, 0, 1)); }},
      {"remove-leaf",
       [&](const Skeleton& s) -> std::optional<Edit> {
         auto leaf = first_of_degree(s, 1);
         if (!leaf || s.NodeCount() < 3) return std::nullopt;
         return RemoveNodeEdit(s, *leaf);
       }},
      {"remove-joint",
       [&](const Skeleton& s) -> std::optional<Edit> {
         auto joint = first_of_degree(s, 2);
         if (!joint) return std::nullopt;
         return RemoveNodeEdit(s, *joint);
       }},
      {"articulation",
       [&](const Skeleton& s) -> std::optional<Edit> {
         auto joint = first_of_degree(s, 2);
         if (!joint) return std::nullopt;
         return ArticulationEdit(s, *joint, !s.Get(*joint).articulation);
       }},
      {"midpoint",
       [](const Skeleton& s) -> std::optional<Edit> {
         std::vector<Link> links = s.SortedLinks();
         if (links.empty()) return std::nullopt;
         return MidpointEdit(s, links[0].a, links[0].b);
       }},
      {"link",
       [](const Skeleton& s) -> std::optional<Edit> {
         std::vector<NodeId> ids = s.SortedIds();
         for (NodeId a : ids)
           for (NodeId b : ids)
             if (a < b && !s.HasLink(a, b)) return LinkEdit(s, a, b);
         return std::nullopt;
       }},
      {"unlink-in-loop",
       [](const Skeleton& s) -> std::optional<Edit> {
         for (const Link& l : s.SortedLinks())
           if (s.Degree(l.a) == 2 && s.Degree(l.b) >= 2) {
             Skeleton t = s;
             if (!t.RemoveLink(l.a, l.b).ok()) continue;
             if (AreConnected(t, std::vector<NodeId>{l.a, l.b})) return UnlinkEdit(s, l.a, l.b);
           }
         return std::nullopt;
       }},
  };
  int checked = 0;
  for (const NamedSkeleton& ns : HandMadeSkeletons()) {
    for (const auto& [op, make] : makers) {
      std::optional<Edit> edit = make(ns.skeleton);
      if (!edit) continue;
      SCOPED_TRACE(ns.name + " / " + op);
      Document doc(ns.skeleton);
      ASSERT_OK(doc.Commit("alice", *edit, op));
      Skeleton after = doc.skeleton();
      ASSERT_OK(Validate(after));
      StatusOr<Committed> undo = doc.Undo("alice");
      ASSERT_OK(undo);
      EXPECT_EQ(undo->revision, 2u);
      EXPECT_EQ(undo->op, op);
      EXPECT_EQ(undo->edit, Inverse(*edit));
      EXPECT_TRUE(doc.skeleton() == ns.skeleton) << Skeleton::Describe(ns.skeleton, doc.skeleton());
      ASSERT_OK(Validate(doc.skeleton()));
      StatusOr<Committed> redo = doc.Redo("alice");
      ASSERT_OK(redo);
      EXPECT_EQ(redo->revision, 3u);
      EXPECT_EQ(redo->edit, *edit);
      EXPECT_TRUE(doc.skeleton() == after) << Skeleton::Describe(after, doc.skeleton());
      EXPECT_EQ(doc.History("alice")->undo.size(), 1u);
      EXPECT_TRUE(doc.History("alice")->redo.empty());
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

// The conflict rule (docs/architecture.md, "Undo and conflicts"), step by step:
// alice moves node 3, bob moves node 3.
TEST(DocumentTest, UndoConflictNamesTheNodeWhoAndWhen) {
  Document doc(MakeChain(6));
  const Skeleton original = doc.skeleton();
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(3), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(3), Vec3(0, 0, 1)), "move"));
  ASSERT_EQ(doc.revision(), 2u);
  const Skeleton both = doc.skeleton();

  Status refused = ToStatus(doc.Undo("alice"));
  EXPECT_CODE(refused, kFailedPrecondition);
  EXPECT_EQ(refused.reason(), "UNDO_CONFLICT");
  EXPECT_THAT(refused.nodes(), ElementsAre(N(3)));
  EXPECT_THAT(refused.message(), HasSubstr("node 3 was changed by bob at revision 2"));
  EXPECT_EQ(doc.revision(), 2u);
  EXPECT_TRUE(doc.skeleton() == both);
  std::vector<Conflict> conflicts = doc.UndoConflicts("alice");
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].difference.kind, DifferenceKind::kNodeChanged);
  EXPECT_EQ(conflicts[0].difference.node, N(3));
  EXPECT_EQ(conflicts[0].last_change, (LastChange{"bob", 2}));

  StatusOr<Committed> bob_undo = doc.Undo("bob");
  ASSERT_OK(bob_undo);
  EXPECT_EQ(bob_undo->revision, 3u);
  EXPECT_EQ(bob_undo->step_revision, 2u);
  EXPECT_EQ(doc.LastChangeOf(N(3)), (LastChange{"bob", 3}));
  EXPECT_TRUE(doc.UndoConflicts("alice").empty());
  StatusOr<Committed> alice_undo = doc.Undo("alice");
  ASSERT_OK(alice_undo);
  EXPECT_EQ(alice_undo->revision, 4u);
  EXPECT_TRUE(doc.skeleton() == original);
}

TEST(DocumentTest, UndoIsAllowedWhenOthersChangedOtherNodes) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(3), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(5), Vec3(0, 0, 1)), "move"));
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_EQ(doc.skeleton().Get(N(3)).position, Vec3(3, 0, 0));
  EXPECT_EQ(doc.skeleton().Get(N(5)).position, Vec3(5, 0, 1));  // bob's work stays
}

TEST(DocumentTest, UndoIsAllowedWhenAnotherUserRestoredTheValues) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(3), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(3), Vec3(0, 0, 1)), "move"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(3), Vec3(0, 0, -1)), "move"));
  EXPECT_OK(doc.Undo("alice"));  // node 3 holds what alice left, whoever touched it
}

TEST(DocumentTest, ConflictReportsEveryDifferingNode) {
  Document doc(MakeChain(6));
  EditBuilder b(doc.skeleton());
  for (std::uint64_t id : {1, 2, 3}) b.SetRadius(N(id), 0.75);
  ASSERT_OK(doc.Commit("alice", b.Finish(), "set-radius"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Commit("carol", SetRadiusEdit(doc.skeleton(), N(3), 0.5), "set-radius"));
  Status refused = ToStatus(doc.Undo("alice"));
  EXPECT_EQ(refused.reason(), "UNDO_CONFLICT");
  EXPECT_THAT(refused.nodes(), ElementsAre(N(1), N(3)));
  EXPECT_THAT(refused.message(), HasSubstr("node 1 was changed by bob at revision 2"));
  EXPECT_THAT(refused.message(), HasSubstr("node 3 was changed by carol at revision 3"));
  EXPECT_THAT(refused.message(), HasSubstr("cannot undo set-radius (revision 1)"));
}

TEST(DocumentTest, ConflictOnARemovedNodeAndOnLinks) {
  Document doc(MakeChain(5));
  // alice adds node 5 to node 4; bob adds node 6 to alice's node 5.
  ASSERT_OK(doc.Commit("alice", AddLeafEdit(doc.skeleton(), N(4), Vec3(1, 0, 0)), "add-node"));
  ASSERT_OK(doc.Commit("bob", AddLeafEdit(doc.skeleton(), N(5), Vec3(1, 0, 0)), "add-node"));
  std::vector<Conflict> c = doc.UndoConflicts("alice");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].difference.kind, DifferenceKind::kExtraLinks);
  EXPECT_EQ(c[0].difference.node, N(5));
  EXPECT_EQ(c[0].last_change, (LastChange{"bob", 2}));
  EXPECT_THAT(c[0].message, HasSubstr("node 5 was linked to other nodes by bob at revision 2"));
  EXPECT_CODE(doc.Undo("alice"), kFailedPrecondition);

  // bob removes his node and alice's: alice's undo now finds node 5 gone.
  ASSERT_OK(doc.Commit("bob", RemoveNodeEdit(doc.skeleton(), N(6)), "remove"));
  ASSERT_OK(doc.Commit("bob", RemoveNodeEdit(doc.skeleton(), N(5)), "remove"));
  c = doc.UndoConflicts("alice");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].difference.kind, DifferenceKind::kNodeMissing);
  EXPECT_EQ(c[0].message, "node 5 was removed by bob at revision 4");
  EXPECT_EQ(c[1].difference.kind, DifferenceKind::kLinkMissing);
  EXPECT_EQ(c[1].message, "link 4-5 was removed by bob at revision 4");
  Status refused = ToStatus(doc.Undo("alice"));
  EXPECT_THAT(refused.nodes(), ElementsAre(N(4), N(5)));
}

TEST(DocumentTest, ConflictWhenALinkTheStepRemovedIsBack) {
  Document doc(MakeRing(6));
  ASSERT_OK(doc.Commit("alice", UnlinkEdit(doc.skeleton(), N(0), N(1)), "unlink"));
  ASSERT_OK(doc.Commit("bob", LinkEdit(doc.skeleton(), N(0), N(1)), "link"));
  std::vector<Conflict> c = doc.UndoConflicts("alice");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].difference.kind, DifferenceKind::kLinkPresent);
  EXPECT_EQ(c[0].message, "link 0-1 was added back by bob at revision 2");
  // bob's undo removes his link again; alice's is then allowed.
  ASSERT_OK(doc.Undo("bob"));
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_TRUE(doc.skeleton() == MakeRing(6));
}

// alice clears an articulation; bob then links the node (its flag was already
// off, so bob's edit leaves its values alone). Undoing alice's step would flag
// a node with three links.
TEST(DocumentTest, ConflictWhenUndoWouldFlagANonJoint) {
  Skeleton s =
      Build({{0, 0, 0, 0, 0.2}, {1, 1, 0, 0, 0.2, true}, {2, 2, 0, 0, 0.2}, {3, 1, 1, 0, 0.2}},
            {{0, 1}, {1, 2}, {0, 3}});
  Document doc(s);
  ASSERT_OK(doc.Commit("alice", ArticulationEdit(doc.skeleton(), N(1), false), "articulation"));
  ASSERT_OK(doc.Commit("bob", LinkEdit(doc.skeleton(), N(1), N(3)), "link"));
  std::vector<Conflict> c = doc.UndoConflicts("alice");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].difference.kind, DifferenceKind::kArticulation);
  EXPECT_EQ(c[0].difference.node, N(1));
  EXPECT_EQ(c[0].last_change, (LastChange{"bob", 2}));
  Skeleton before = doc.skeleton();
  EXPECT_CODE(doc.Undo("alice"), kFailedPrecondition);
  EXPECT_TRUE(doc.skeleton() == before);
}

TEST(DocumentTest, RedoFollowsTheSameRule) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(3), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Undo("alice"));  // revision 2
  ASSERT_OK(doc.Commit("bob", SetRadiusEdit(doc.skeleton(), N(3), 1.5), "set-radius"));
  Status refused = ToStatus(doc.Redo("alice"));
  EXPECT_CODE(refused, kFailedPrecondition);
  EXPECT_EQ(refused.reason(), "REDO_CONFLICT");
  EXPECT_THAT(refused.nodes(), ElementsAre(N(3)));
  EXPECT_THAT(refused.message(), HasSubstr("cannot redo move (revision 2)"));
  EXPECT_THAT(refused.message(), HasSubstr("node 3 was changed by bob at revision 3"));
  EXPECT_EQ(doc.RedoConflicts("alice").size(), 1u);
  ASSERT_OK(doc.Undo("bob"));
  StatusOr<Committed> redo = doc.Redo("alice");
  ASSERT_OK(redo);
  EXPECT_EQ(redo->revision, 5u);
  EXPECT_EQ(redo->step_revision, 2u);  // the undo it redoes
  EXPECT_EQ(doc.skeleton().Get(N(3)).position, Vec3(3, 1, 0));
  EXPECT_EQ(doc.LastChangeOf(N(3)), (LastChange{"alice", 5}));
}

TEST(DocumentTest, ANewEditClearsOnlyThatUsersRedo) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(4), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Undo("alice"));
  ASSERT_OK(doc.Undo("bob"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(5), Vec3(0, 1, 0)), "move"));
  EXPECT_FALSE(doc.CanRedo("bob"));
  EXPECT_TRUE(doc.CanRedo("alice"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move"));
  EXPECT_FALSE(doc.CanRedo("alice"));
  EXPECT_CODE(doc.Redo("alice"), kFailedPrecondition);
}

TEST(DocumentTest, SameMergeKeyIsOneStep) {
  Document doc(MakeChain(6));
  const Skeleton original = doc.skeleton();
  for (int i = 0; i < 5; ++i)
    ASSERT_OK(
        doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 0.25, 0)), "move", "drag-1"));
  ASSERT_EQ(doc.revision(), 5u);
  const UserHistory* h = doc.History("alice");
  ASSERT_EQ(h->undo.size(), 1u);
  EXPECT_EQ(h->undo.back().revision, 5u);
  ASSERT_EQ(h->undo.back().edit.changed_nodes.size(), 1u);
  EXPECT_EQ(h->undo.back().edit.changed_nodes[0].before, original.Get(N(2)));
  EXPECT_EQ(h->undo.back().edit.changed_nodes[0].after.position, Vec3(2, 1.25, 0));
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_TRUE(doc.skeleton() == original);
}

TEST(DocumentTest, MergeKeysThatDifferOrAreEmptyMakeSeparateSteps) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag-1"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag-2"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move"));
  EXPECT_EQ(doc.History("alice")->undo.size(), 4u);
}

TEST(DocumentTest, MergeSurvivesOtherUsersWorkElsewhere) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_OK(doc.Commit("bob", MoveEdit(doc.skeleton(), N(5), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  EXPECT_EQ(doc.History("alice")->undo.size(), 1u);
  EXPECT_EQ(doc.History("alice")->undo.back().revision, 3u);
  EXPECT_EQ(doc.History("bob")->undo.size(), 1u);
}

TEST(DocumentTest, MergeStopsWhenSomeoneElseTouchedTheNodes) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_OK(doc.Commit("bob", SetRadiusEdit(doc.skeleton(), N(2), 1.0), "set-radius"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_EQ(doc.History("alice")->undo.size(), 2u);
  // Undoing the second part of the drag keeps bob's radius.
  ASSERT_OK(doc.Undo("alice"));
  EXPECT_EQ(doc.skeleton().Get(N(2)).radius, 1.0);
  EXPECT_EQ(doc.skeleton().Get(N(2)).position, Vec3(2, 1, 0));
}

TEST(DocumentTest, UndoEndsADrag) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_EQ(doc.History("alice")->undo.size(), 1u);
  ASSERT_OK(doc.Undo("alice"));
  ASSERT_OK(doc.Redo("alice"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  EXPECT_EQ(doc.History("alice")->undo.size(), 2u);
}

TEST(DocumentTest, ADragBackToItsStartLeavesNoStep) {
  Document doc(MakeChain(6));
  ASSERT_OK(doc.Commit("alice", SetRadiusEdit(doc.skeleton(), N(4), 1.0), "set-radius"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "drag"));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, -1, 0)), "move", "drag"));
  const UserHistory* h = doc.History("alice");
  ASSERT_EQ(h->undo.size(), 1u);
  EXPECT_EQ(h->undo.back().op, "set-radius");
}

TEST(DocumentTest, StacksAreCappedOldestFirst) {
  Document doc(MakeChain(4), 0, DocumentOptions{3});
  for (int i = 0; i < 5; ++i)
    ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  const UserHistory* h = doc.History("alice");
  ASSERT_EQ(h->undo.size(), 3u);
  EXPECT_EQ(h->undo.front().revision, 3u);
  for (int i = 0; i < 3; ++i) ASSERT_OK(doc.Undo("alice"));
  EXPECT_CODE(doc.Undo("alice"), kFailedPrecondition);
  EXPECT_EQ(doc.skeleton().Get(N(1)).position, Vec3(1, 2, 0));
  EXPECT_EQ(doc.History("alice")->redo.size(), 3u);
}

TEST(DocumentTest, ImportCreatesNoChangeRecords) {
  Document doc(MakeRandomTree(20000, 3));
  EXPECT_EQ(doc.ChangeRecordCount(), 0u);
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(17), Vec3(0, 1, 0)), "move"));
  EXPECT_EQ(doc.ChangeRecordCount(), 1u);
  NodeId leaf{0};
  for (NodeId id : doc.skeleton().SortedIds())
    if (doc.skeleton().Degree(id) == 1) {
      leaf = id;
      break;
    }
  NodeId parent = doc.skeleton().Neighbors(leaf)[0];
  ASSERT_OK(doc.Commit("alice", RemoveNodeEdit(doc.skeleton(), leaf), "remove"));
  // The leaf, its parent (a link end) and the link.
  EXPECT_EQ(doc.ChangeRecordCount(), parent == N(17) || leaf == N(17) ? 3u : 4u);
}

TEST(DocumentTest, HistoryRoundTripsThroughData) {
  auto script = [](Document& doc, std::vector<std::string>* log) {
    auto note = [&](const Status& st) {
      log->push_back(st.ToString() + " @" + std::to_string(doc.revision()));
    };
    note(ToStatus(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "d")));
    note(ToStatus(doc.Commit("alice", MoveEdit(doc.skeleton(), N(2), Vec3(0, 1, 0)), "move", "d")));
    note(ToStatus(doc.Commit("bob", SetRadiusEdit(doc.skeleton(), N(2), 0.9), "set-radius")));
    note(ToStatus(doc.Undo("alice")));
    note(ToStatus(doc.Undo("bob")));
    note(ToStatus(doc.Undo("alice")));
    note(ToStatus(doc.Redo("alice")));
    note(ToStatus(doc.Commit("bob", AddLeafEdit(doc.skeleton(), N(3), Vec3(0, 0, 1)), "add-node")));
    note(ToStatus(doc.Redo("bob")));
    note(ToStatus(doc.Undo("bob")));
  };
  // Part one on the original; then the same part two on the original and on a
  // document rebuilt from (skeleton, revision, stored history).
  Document original(MakeStar(3, 3));
  std::vector<std::string> log1;
  script(original, &log1);
  HistoryData stored = original.ExportHistory();
  Document restored(original.skeleton(), original.revision());
  ASSERT_OK(restored.RestoreHistory(stored));
  EXPECT_EQ(restored.ExportHistory(), stored);
  EXPECT_EQ(restored.Users(), (std::vector<std::string>{"alice", "bob"}));

  std::vector<std::string> log_a, log_b;
  script(original, &log_a);
  script(restored, &log_b);
  EXPECT_EQ(log_a, log_b);
  EXPECT_TRUE(original.skeleton() == restored.skeleton());
  EXPECT_EQ(original.ExportHistory(), restored.ExportHistory());
  // The script hits conflicts as well as successes.
  int refused = 0;
  for (const std::string& line : log_a) refused += line.rfind("FAILED_PRECONDITION", 0) == 0;
  EXPECT_GT(refused, 0);
  EXPECT_LT(refused, static_cast<int>(log_a.size()));
}

TEST(DocumentTest, RestoreHistoryRefusesBadDataAndChangesNothing) {
  Document doc(MakeChain(4));
  ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  HistoryData good = doc.ExportHistory();

  HistoryData future = good;
  future.users["alice"].undo.back().revision = 7;
  Status st = doc.RestoreHistory(future);
  EXPECT_CODE(st, kInvalidArgument);
  EXPECT_EQ(st.reason(), "BAD_HISTORY");

  HistoryData nameless = good;
  nameless.users[""] = UserHistory();
  EXPECT_CODE(doc.RestoreHistory(nameless), kInvalidArgument);

  HistoryData bad_record = good;
  bad_record.node_changes.push_back({N(2), LastChange{"bob", 0}});
  st = doc.RestoreHistory(bad_record);
  EXPECT_CODE(st, kInvalidArgument);
  EXPECT_THAT(st.nodes(), ElementsAre(N(2)));

  EXPECT_EQ(doc.ExportHistory(), good);
  EXPECT_OK(doc.Undo("alice"));
}

TEST(DocumentTest, RestoredHistoryIsCappedToTheOptions) {
  Document doc(MakeChain(4));
  for (int i = 0; i < 6; ++i)
    ASSERT_OK(doc.Commit("alice", MoveEdit(doc.skeleton(), N(1), Vec3(0, 1, 0)), "move"));
  Document small(doc.skeleton(), doc.revision(), DocumentOptions{2});
  ASSERT_OK(small.RestoreHistory(doc.ExportHistory()));
  ASSERT_EQ(small.History("alice")->undo.size(), 2u);
  EXPECT_EQ(small.History("alice")->undo.front().revision, 5u);
}

TEST(DocumentTest, EditsPruneEverySelection) {
  Document doc(MakeStar(3, 2));  // centre 0; arms 1-2, 3-4, 5-6
  SelectionRequest nodes;
  nodes.nodes = {N(2), N(4), N(6)};
  ASSERT_OK(doc.Select("alice", nodes));
  SelectionRequest branch;
  branch.target = SelectTarget::kBranches;
  branch.branches = {MakeLink(N(0), N(3))};
  ASSERT_OK(doc.Select("bob", branch));
  ASSERT_TRUE(doc.FindSelection("bob")->ContainsBranchLink(MakeLink(N(0), N(3))));

  ASSERT_OK(doc.Commit("carol", RemoveNodeEdit(doc.skeleton(), N(4)), "remove"));
  EXPECT_EQ(doc.FindSelection("alice")->SortedNodes(), (std::vector<NodeId>{N(2), N(6)}));
  EXPECT_TRUE(doc.FindSelection("bob")->ContainsBranchLink(MakeLink(N(0), N(3))));
  ASSERT_OK(doc.Commit("carol", RemoveNodeEdit(doc.skeleton(), N(3)), "remove"));
  EXPECT_EQ(doc.FindSelection("bob")->BranchCount(), 0u);
  // Undo of the removal does not bring the selection back (it was pruned, not
  // a selection step), and the selection's own undo skips what is gone.
  ASSERT_OK(doc.Undo("carol"));
  EXPECT_EQ(doc.FindSelection("bob")->BranchCount(), 0u);
  ASSERT_OK(doc.UndoSelection("alice"));
  EXPECT_TRUE(doc.FindSelection("alice")->empty());
  ASSERT_OK(doc.RedoSelection("alice"));
  EXPECT_EQ(doc.FindSelection("alice")->SortedNodes(), (std::vector<NodeId>{N(2), N(6)}));
}

TEST(DocumentTest, SelectionsRoundTripThroughData) {
  Document doc(MakeChain(6));
  SelectionRequest r;
  r.nodes = {N(1), N(2)};
  ASSERT_OK(doc.Select("alice", r));
  r.mode = SelectMode::kAdd;
  r.nodes = {N(4)};
  ASSERT_OK(doc.Select("alice", r));
  ASSERT_OK(doc.UndoSelection("alice"));
  auto stored = doc.ExportSelections();
  Document copy(doc.skeleton(), doc.revision());
  ASSERT_OK(copy.RestoreSelections(stored));
  EXPECT_EQ(copy.ExportSelections(), stored);
  ASSERT_OK(copy.RedoSelection("alice"));
  EXPECT_EQ(copy.FindSelection("alice")->SortedNodes(), (std::vector<NodeId>{N(1), N(2), N(4)}));
}

}  // namespace
}  // namespace skeletonlab
