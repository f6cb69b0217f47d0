#include "skeletonlab/ops/prune.h"

#include <gtest/gtest.h>

#include "branch_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::Prune;
using ops::PruneParams;

TEST(PruneTest, RemovesTheLeafAndTheNextNodeBecomesTheLeaf) {
  Skeleton s = MakeHuman();
  PruneParams p;
  p.branch = Ln(3, 4);  // the left arm 2-3-4-5, any of its links names it
  StatusOr<OpResult> r = Prune(s, p);
  ASSERT_OK(r);
  const Edit& e = r->edit;
  ASSERT_EQ(e.removed_nodes.size(), 1u);
  EXPECT_EQ(e.removed_nodes[0].id, N(5));
  EXPECT_EQ(e.removed_links, std::vector<Link>{Ln(4, 5)});
  EXPECT_TRUE(e.added_nodes.empty());
  EXPECT_TRUE(e.added_links.empty());
  // The elbow becomes a leaf: its articulation flag is cleared in the same edit.
  ASSERT_EQ(e.changed_nodes.size(), 1u);
  EXPECT_EQ(e.changed_nodes[0].after.id, N(4));
  EXPECT_FALSE(e.changed_nodes[0].after.articulation);
  EXPECT_EQ(r->report.nodes, Ids({4}));
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, e, &after));
  EXPECT_EQ(after.Degree(N(4)), 1u);
}

TEST(PruneTest, ABranchOfOneLinkDisappearsIntoItsBranchingEnd) {
  Skeleton s = MakeStar(3, 1);  // centre 0, leaves 1, 2, 3
  PruneParams p;
  p.branch = Ln(0, 2);
  StatusOr<OpResult> r = Prune(s, p);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.removed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.removed_nodes[0].id, N(2));
  EXPECT_EQ(r->report.nodes, Ids({0}));
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(KindOf(after, N(0)), NodeKind::kJoint);
}

TEST(PruneTest, AChainBetweenTwoLeavesLosesTheChosenLeaf) {
  Skeleton s = MakeChain(7);
  PruneParams p;
  p.branch = Ln(2, 3);
  StatusOr<OpResult> r = Prune(s, p);  // default: the end with the larger id
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.removed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.removed_nodes[0].id, N(6));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  p.leaf = N(0);
  r = Prune(s, p);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.removed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.removed_nodes[0].id, N(0));
  EXPECT_EQ(r->report.nodes, Ids({1}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(PruneTest, AChainOfTwoNodesLeavesAnIsolatedNode) {
  Skeleton s = MakeChain(2);
  PruneParams p;
  p.branch = Ln(0, 1);
  StatusOr<OpResult> r = Prune(s, p);
  ASSERT_OK(r);
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 1u);
  EXPECT_TRUE(after.Contains(N(0)));
}

TEST(PruneTest, RefusesBranchesWithoutALeaf) {
  struct Case {
    Skeleton s;
    Link branch;
    std::vector<NodeId> ends;
  };
  std::vector<Case> cases;
  cases.push_back({MakeTheta(), Ln(3, 4), Ids({0, 1})});  // internal
  cases.push_back({MakeLasso(), Ln(1, 2), Ids({0, 0})});  // looping
  cases.push_back({MakeRing(8), Ln(3, 4), Ids({0, 0})});  // ring
  for (const Case& c : cases) {
    PruneParams p;
    p.branch = c.branch;
    StatusOr<OpResult> r = Prune(c.s, p);
    EXPECT_CODE(r, kFailedPrecondition);
    EXPECT_EQ(r.status().reason(), "NOT_LEAF_ENDING");
    EXPECT_EQ(r.status().nodes(), c.ends);
  }
}

TEST(PruneTest, RefusesUnknownBranchesAndWrongLeaves) {
  Skeleton s = MakeHuman();
  PruneParams p;
  p.branch = Ln(4, 99);
  StatusOr<OpResult> r = Prune(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({99}));
  p.branch = Ln(3, 5);  // both exist, not linked
  r = Prune(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().reason(), "UNKNOWN_BRANCH");
  EXPECT_EQ(r.status().nodes(), Ids({3, 5}));
  p.branch = Ln(3, 4);
  p.leaf = N(2);  // the branching end, not a leaf
  r = Prune(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "NOT_A_LEAF_OF_BRANCH");
  EXPECT_EQ(r.status().nodes(), Ids({2}));
  p.leaf = N(5);  // the right one may be given
  EXPECT_OK(Prune(s, p));
}

TEST(PruneTest, ApplyValidateUndoOnEveryLeafEndingBranch) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    std::size_t tried = 0;
    for (const Branch& br : Branches(s)) {
      PruneParams p;
      p.branch = br.Reference();
      // The neuron's soma is protected by default (annotations_test.cc): here
      // every leaf is pruned.
      p.protect = Protection::LocksOnly();
      StatusOr<OpResult> r = Prune(s, p);
      if (br.kind != BranchKind::kLeafEnding) {
        EXPECT_CODE(r, kFailedPrecondition);
        continue;
      }
      ASSERT_OK(r);
      EXPECT_EQ(r->edit.removed_nodes.size(), 1u);
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name << " " << ToString(p.branch);
      if (++tried == 40) break;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
