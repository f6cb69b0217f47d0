#include "skeletonlab/ops/remove_branch.h"

#include <gtest/gtest.h>

#include "branch_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::InternalBranchPolicy;
using ops::RemoveBranch;
using ops::RemoveBranchParams;

std::vector<NodeId> RemovedIds(const Edit& e) {
  std::vector<NodeId> out;
  for (const Node& n : e.removed_nodes) out.push_back(n.id);
  return out;
}

// Regression (docs/architecture.md, "The original tool's defects"): deleting a
// branch removed at most one node.
TEST(RemoveBranchTest, LeafEndingRemovesEveryNodeButTheBranchingEnd) {
  Skeleton s = MakeHuman();
  RemoveBranchParams p;
  p.branch = Ln(4, 5);  // the left arm 2-3-4-5
  StatusOr<OpResult> r = RemoveBranch(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({3, 4, 5}));
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{Ln(2, 3), Ln(3, 4), Ln(4, 5)}));
  EXPECT_TRUE(r->edit.changed_nodes.empty());
  EXPECT_EQ(r->report.nodes, Ids({2}));
  EXPECT_EQ(r->report.branches, std::vector<Link>{Ln(2, 3)});
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 14u);
  EXPECT_EQ(KindOf(after, N(2)), NodeKind::kBranching);  // neck, right arm, spine
}

TEST(RemoveBranchTest, InternalMergesTheEndsAtTheMidpoint) {
  Skeleton s = MakeTheta();  // 0 (0,0,0) and 1 (4,0,0) joined by 0-2-1, 0-3-4-1, 0-5-6-7-1
  RemoveBranchParams p;
  p.branch = Ln(3, 4);
  StatusOr<OpResult> r = RemoveBranch(s, p);
  ASSERT_OK(r);
  const Edit& e = r->edit;
  EXPECT_EQ(RemovedIds(e), Ids({1, 3, 4}));
  ASSERT_EQ(e.changed_nodes.size(), 1u);
  EXPECT_EQ(e.changed_nodes[0].after.id, N(0));
  EXPECT_EQ(e.changed_nodes[0].after.position, Vec3(2, 0, 0));
  EXPECT_EQ(e.changed_nodes[0].after.radius, 0.3);
  // 1's link to 2 would duplicate 0-2 and is dropped; its link to 7 moves to 0.
  EXPECT_EQ(e.added_links, std::vector<Link>{Ln(0, 7)});
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, e, &after));
  EXPECT_EQ(after.Neighbors(N(0)).size(), 3u);
  EXPECT_EQ(KindOf(after, N(2)), NodeKind::kLeaf);
  EXPECT_EQ(CountLoops(after), 1u);
  EXPECT_EQ(r->report.nodes, Ids({0}));
}

TEST(RemoveBranchTest, InternalKeepStartOrEnd) {
  Skeleton s = MakeTheta();
  RemoveBranchParams p;
  p.branch = Ln(0, 3);
  p.internal_policy = InternalBranchPolicy::kKeepStart;
  StatusOr<OpResult> r = RemoveBranch(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 3, 4}));
  EXPECT_TRUE(r->edit.changed_nodes.empty());  // 0 keeps its position and radius
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));

  p.internal_policy = InternalBranchPolicy::kKeepEnd;
  r = RemoveBranch(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({0, 3, 4}));
  EXPECT_TRUE(r->edit.changed_nodes.empty());  // 1 keeps (4, 0, 0)
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{Ln(1, 5)});
  EXPECT_EQ(r->report.nodes, Ids({1}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(N(1)).position, Vec3(4, 0, 0));
}

TEST(RemoveBranchTest, InternalBranchOfOneLink) {
  // Two stars joined by the link 0-3.
  Skeleton s = Build({{0, 0, 0, 0, 0.5},
                      {1, -1, 1, 0, 0.2},
                      {2, -1, -1, 0, 0.2},
                      {3, 2, 0, 0, 0.7},
                      {4, 3, 1, 0, 0.2},
                      {5, 3, -1, 0, 0.2}},
                     {{0, 1}, {0, 2}, {0, 3}, {3, 4}, {3, 5}});
  RemoveBranchParams p;
  p.branch = Ln(0, 3);
  StatusOr<OpResult> r = RemoveBranch(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({3}));
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(1, 0, 0));
  EXPECT_DOUBLE_EQ(r->edit.changed_nodes[0].after.radius, 0.6);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Degree(N(0)), 4u);
}

// Regression (docs/architecture.md, "The original tool's defects"): collapsing
// a looping branch crashed.
TEST(RemoveBranchTest, LoopingRemovesTheInteriorAndKeepsTheBranchingNode) {
  Skeleton s = MakeLasso();  // loop 0-1-2-3-0, tail 0-4-5
  RemoveBranchParams p;
  p.branch = Ln(2, 3);
  StatusOr<OpResult> r = RemoveBranch(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2, 3}));
  EXPECT_EQ(r->report.nodes, Ids({0}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(KindOf(after, N(0)), NodeKind::kLeaf);
  EXPECT_EQ(CountLoops(after), 0u);
}

TEST(RemoveBranchTest, LoopingOfTheSmallestSize) {
  // Branching node 0 with a loop 0-1-2-0 and two tails.
  Skeleton s = Build({{0, 0, 0, 0, 0.3},
                      {1, 1, 1, 0, 0.2},
                      {2, 1, -1, 0, 0.2},
                      {3, -1, 0, 0, 0.2},
                      {4, 0, 2, 0, 0.2}},
                     {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {0, 4}});
  RemoveBranchParams p;
  p.branch = Ln(1, 2);
  StatusOr<OpResult> r = RemoveBranch(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1, 2}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(KindOf(after, N(0)), NodeKind::kJoint);
}

TEST(RemoveBranchTest, RefusesRingsAndWholeChains) {
  RemoveBranchParams p;
  p.branch = Ln(2, 3);
  StatusOr<OpResult> r = RemoveBranch(MakeRing(6), p);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "RING");
  EXPECT_EQ(r.status().nodes(), Ids({0}));
  r = RemoveBranch(MakeChain(7), p);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "WHOLE_COMPONENT");
  EXPECT_EQ(r.status().nodes(), Ids({0, 6}));
}

TEST(RemoveBranchTest, RefusesUnknownBranches) {
  RemoveBranchParams p;
  p.branch = Ln(7, 70);
  StatusOr<OpResult> r = RemoveBranch(MakeHuman(), p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({70}));
  p.branch = Ln(0, 5);
  r = RemoveBranch(MakeHuman(), p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({0, 5}));
}

TEST(RemoveBranchTest, ApplyValidateUndoOnEveryBranchWithEveryPolicy) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    std::size_t tried = 0;
    for (const Branch& br : Branches(s)) {
      for (InternalBranchPolicy policy :
           {InternalBranchPolicy::kMergeMidpoint, InternalBranchPolicy::kKeepStart,
            InternalBranchPolicy::kKeepEnd}) {
        RemoveBranchParams p;
        p.branch = br.Reference();
        p.internal_policy = policy;
        p.protect = Protection::LocksOnly();  // somas too (annotations_test.cc)
        StatusOr<OpResult> r = RemoveBranch(s, p);
        bool whole = br.kind == BranchKind::kRing ||
                     (br.kind == BranchKind::kLeafEnding && s.Degree(br.front()) == 1);
        if (whole) {
          EXPECT_CODE(r, kFailedPrecondition);
          continue;
        }
        ASSERT_OK(r);
        // Leaf-ending: all but the branching end; internal: the interior and one
        // end; looping: the interior.
        std::size_t expected =
            br.kind == BranchKind::kLooping ? br.nodes.size() - 2 : br.nodes.size() - 1;
        EXPECT_EQ(r->edit.removed_nodes.size(), expected) << named.name;
        EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name << " " << ToString(p.branch);
      }
      if (++tried == 40) break;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
