#include "skeletonlab/ops/merge.h"

#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::Merge;
using ops::MergeParams;
using ops::MergePosition;

TEST(MergeTest, MidpointMergeOfTwoLeavesCreatesALoopingBranch) {
  Skeleton s = MakeStar(3, 2);  // arms 0-1-2, 0-3-4, 0-5-6
  Vec3 p2 = s.Get(NodeId{2}).position, p4 = s.Get(NodeId{4}).position;
  StatusOr<OpResult> r = Merge(s, {NodeId{2}, NodeId{4}, MergePosition::kMidpoint});
  ASSERT_OK(r);
  const Edit& e = r->edit;
  EXPECT_EQ(e.removed_nodes, std::vector<Node>{s.Get(NodeId{4})});
  EXPECT_EQ(e.removed_links, std::vector<Link>{L(3, 4)});
  EXPECT_EQ(e.added_links, std::vector<Link>{L(2, 3)});
  ASSERT_EQ(e.changed_nodes.size(), 1u);
  EXPECT_EQ(e.changed_nodes[0].after, MakeNode(2, 0.5 * (p2 + p4), 0.5 * (0.4 + 0.4)));
  EXPECT_EQ(r->report.nodes, Ids({2, 4}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, e, &after));
  EXPECT_EQ(CountBranches(after).looping, 1u);
  EXPECT_EQ(CountLoops(after), 1u);
}

TEST(MergeTest, KeepAKeepsThePositionAndRadiusOfA) {
  Skeleton s = MakeChain(4);
  StatusOr<OpResult> r = Merge(s, {NodeId{0}, NodeId{3}, MergePosition::kKeepA});
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.changed_nodes.empty());
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(0, 2)});
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.SortedLinks(), (std::vector<Link>{L(0, 1), L(0, 2), L(1, 2)}));
}

TEST(MergeTest, JoinsTwoComponents) {
  Skeleton s = MakeTwoComponents();  // chain 0-1-2, star 10 with 11, 12, 13
  StatusOr<OpResult> r = Merge(s, {NodeId{2}, NodeId{11}, MergePosition::kMidpoint});
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountComponents(after), 1u);
  EXPECT_EQ(after.Get(NodeId{2}).position, Vec3(6.5, 0, 0));
  EXPECT_TRUE(after.HasLink(NodeId{2}, NodeId{10}));
}

TEST(MergeTest, ACommonNeighbourKeepsOneLink) {
  Skeleton s = MakeStar(3, 1);  // 0 with leaves 1, 2, 3
  StatusOr<OpResult> r = Merge(s, {NodeId{1}, NodeId{2}, MergePosition::kKeepA});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.removed_links, std::vector<Link>{L(0, 2)});
  EXPECT_TRUE(r->edit.added_links.empty());
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Degree(NodeId{0}), 2u);
}

TEST(MergeTest, ClearsTheFlagOfAnArticulationThatGainsLinks) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = Merge(s, {NodeId{4}, NodeId{13}, MergePosition::kKeepA});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_FALSE(r->edit.changed_nodes[0].after.articulation);
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(MergeTest, RefusesLinkedNodes) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Merge(s, {NodeId{1}, NodeId{2}, MergePosition::kMidpoint});
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "ALREADY_LINKED");
  EXPECT_EQ(r.status().nodes(), Ids({1, 2}));
}

TEST(MergeTest, RefusesTheSameNodeAndUnknownNodes) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> same = Merge(s, {NodeId{1}, NodeId{1}, MergePosition::kMidpoint});
  EXPECT_CODE(same, kInvalidArgument);
  EXPECT_EQ(same.status().reason(), "SAME_NODE");
  StatusOr<OpResult> unknown = Merge(s, {NodeId{5}, NodeId{0}, MergePosition::kMidpoint});
  EXPECT_CODE(unknown, kNotFound);
  EXPECT_EQ(unknown.status().nodes(), Ids({5}));
}

TEST(MergeTest, ApplyValidateUndoOnPairsOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::vector<NodeId> ids = SpreadIds(s, 14);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = 0; j < ids.size(); ++j) {
        if (i == j || s.HasLink(ids[i], ids[j])) continue;
        for (MergePosition pos : {MergePosition::kMidpoint, MergePosition::kKeepA}) {
          StatusOr<OpResult> r = Merge(s, {ids[i], ids[j], pos});
          ASSERT_OK(r);
          Skeleton after;
          EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after))
              << named.name << " " << ToString(ids[i]) << " <- " << ToString(ids[j]);
          EXPECT_EQ(after.NodeCount(), s.NodeCount() - 1);
        }
      }
  }
}

}  // namespace
}  // namespace skeletonlab
