#include "skeletonlab/graph/topology.h"

#include <gtest/gtest.h>

#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

std::vector<NodeId> Ids(std::initializer_list<std::uint64_t> v) {
  std::vector<NodeId> out;
  for (auto x : v) out.push_back(NodeId{x});
  return out;
}

TEST(TopologyTest, NodeKindsByDegree) {
  Skeleton s = MakeStar(3, 2);
  EXPECT_EQ(KindOf(s, NodeId{0}), NodeKind::kBranching);
  EXPECT_EQ(KindOf(s, NodeId{1}), NodeKind::kJoint);
  EXPECT_EQ(KindOf(s, NodeId{2}), NodeKind::kLeaf);
  KindCounts k = CountKinds(s);
  EXPECT_EQ(k.branching, 1u);
  EXPECT_EQ(k.joint, 3u);
  EXPECT_EQ(k.leaf, 3u);
  EXPECT_EQ(k.isolated, 0u);
}

TEST(TopologyTest, ChainBetweenTwoLeavesIsOneBranch) {
  Skeleton s = MakeChain(5);
  std::vector<Branch> b = Branches(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].kind, BranchKind::kLeafEnding);
  EXPECT_EQ(b[0].nodes, Ids({0, 1, 2, 3, 4}));
  // Found from any of its links, same orientation.
  for (int i = 0; i < 4; ++i) {
    StatusOr<Branch> from = BranchOf(s, NodeId{std::uint64_t(i + 1)}, NodeId{std::uint64_t(i)});
    ASSERT_OK(from);
    EXPECT_EQ(from->nodes, b[0].nodes);
  }
}

TEST(TopologyTest, RingIsABranch) {
  Skeleton s = MakeRing(6);
  std::vector<Branch> b = Branches(s);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].kind, BranchKind::kRing);
  EXPECT_EQ(b[0].nodes, Ids({0, 1, 2, 3, 4, 5, 0}));
  StatusOr<Branch> from = BranchOf(s, NodeId{3}, NodeId{4});
  ASSERT_OK(from);
  EXPECT_EQ(from->nodes, b[0].nodes);
  EXPECT_EQ(CountLoops(s), 1u);
}

TEST(TopologyTest, ArticulationsLieInsideBranches) {
  Skeleton s = MakeHuman();
  StatusOr<Branch> arm = BranchOf(s, NodeId{4}, NodeId{5});
  ASSERT_OK(arm);
  EXPECT_EQ(arm->kind, BranchKind::kLeafEnding);
  EXPECT_EQ(arm->nodes, Ids({2, 3, 4, 5}));  // starts at the branching end
  BranchCounts c = CountBranches(s);
  EXPECT_EQ(c.leaf_ending, 5u);
  EXPECT_EQ(c.internal, 1u);
  EXPECT_EQ(c.total(), 6u);
  EXPECT_EQ(CountKinds(s).articulation, 4u);
}

TEST(TopologyTest, LoopingAndInternalBranches) {
  Skeleton lasso = MakeLasso();
  std::vector<Branch> b = Branches(lasso);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].kind, BranchKind::kLooping);
  EXPECT_EQ(b[0].nodes, Ids({0, 1, 2, 3, 0}));
  EXPECT_EQ(b[1].kind, BranchKind::kLeafEnding);
  EXPECT_EQ(b[1].nodes, Ids({0, 4, 5}));
  StatusOr<Branch> from = BranchOf(lasso, NodeId{2}, NodeId{3});
  ASSERT_OK(from);
  EXPECT_EQ(from->nodes, b[0].nodes);
  EXPECT_EQ(CountLoops(lasso), 1u);

  Skeleton theta = MakeTheta();
  std::vector<Branch> t = Branches(theta);
  ASSERT_EQ(t.size(), 3u);
  for (const Branch& br : t) EXPECT_EQ(br.kind, BranchKind::kInternal);
  EXPECT_EQ(t[0].nodes, Ids({0, 2, 1}));
  EXPECT_EQ(t[1].nodes, Ids({0, 3, 4, 1}));
  EXPECT_EQ(t[2].nodes, Ids({0, 5, 6, 7, 1}));
  EXPECT_EQ(CountLoops(theta), 2u);
}

TEST(TopologyTest, EveryLinkBelongsToExactlyOneBranch) {
  for (const NamedSkeleton& ns : HandMadeSkeletons()) {
    const Skeleton& s = ns.skeleton;
    std::size_t links = 0;
    for (const Branch& b : Branches(s)) {
      links += b.LinkCount();
      for (std::size_t i = 0; i + 1 < b.nodes.size(); ++i) {
        StatusOr<Branch> other = BranchOf(s, b.nodes[i], b.nodes[i + 1]);
        ASSERT_OK(other);
        EXPECT_EQ(other->nodes, b.nodes) << ns.name;
        EXPECT_EQ(other->kind, b.kind) << ns.name;
      }
    }
    EXPECT_EQ(links, s.LinkCount()) << ns.name;
  }
}

TEST(TopologyTest, BranchOfUnknownOrUnlinked) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(BranchOf(s, NodeId{0}, NodeId{2}), kNotFound);
  EXPECT_CODE(BranchOf(s, NodeId{0}, NodeId{7}), kNotFound);
}

TEST(TopologyTest, ComponentsAndConnectivity) {
  Skeleton s = MakeTwoComponents();
  EXPECT_EQ(CountComponents(s), 2u);
  EXPECT_EQ(CountLoops(s), 0u);
  std::vector<NodeId> same = Ids({0, 2});
  std::vector<NodeId> apart = Ids({0, 11});
  std::vector<NodeId> three = Ids({11, 12, 13});
  EXPECT_TRUE(AreConnected(s, same));
  EXPECT_FALSE(AreConnected(s, apart));
  EXPECT_TRUE(AreConnected(s, three));
  Skeleton big = MakeRandomTree(2000, 3);
  std::vector<NodeId> ends = Ids({0, 1999, 1000, 5});
  EXPECT_TRUE(AreConnected(big, ends));
}

TEST(TopologyTest, MeasuresAreRelativeToTheModel) {
  Skeleton s = MakeChain(4);
  EXPECT_DOUBLE_EQ(BoundingBoxDiagonal(s), 3.0);
  EXPECT_DOUBLE_EQ(MeanRadius(s), 0.25);
  StatusOr<Branch> b = BranchOf(s, NodeId{0}, NodeId{1});
  ASSERT_OK(b);
  EXPECT_DOUBLE_EQ(BranchLength(s, *b), 3.0);
}

}  // namespace
}  // namespace skeletonlab
