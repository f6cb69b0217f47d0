#include "skeletonlab/graph/topology.h"

#include <gtest/gtest.h>

#include <random>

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

// The counts are computed apart from Branches() and Components() (on arrays,
// without building branches): they agree with them on every shape, with ids
// dense or sparse.
TEST(TopologyTest, CountsAgreeWithTheBranchesAndComponents) {
  std::vector<NamedSkeleton> cases = HandMadeSkeletons();
  std::mt19937 rng(7);
  for (int round = 0; round < 60; ++round) {
    Skeleton s;
    const int n = 1 + static_cast<int>(rng() % 60);
    const std::uint64_t stride = round % 2 ? 1 : 1'000'003;  // dense or sparse ids
    for (int i = 0; i < n; ++i) {
      Node node;
      node.id = NodeId{static_cast<std::uint64_t>(i) * stride + 5};
      node.radius = 1;
      ASSERT_OK(s.AddNode(node));
    }
    // A few rings, then random links (chains, loops, branchings, isolated).
    int at = 0;
    for (int ring = 0; ring < static_cast<int>(rng() % 3) && at + 3 <= n; ++ring) {
      int len = 3 + static_cast<int>(rng() % 4);
      if (at + len > n) break;
      for (int k = 0; k < len; ++k)
        s.AddLink(NodeId{static_cast<std::uint64_t>(at + k) * stride + 5},
                  NodeId{static_cast<std::uint64_t>(at + (k + 1) % len) * stride + 5})
            .ok();
      at += len;
    }
    const int links = static_cast<int>(rng() % (2 * (n - at) + 1));
    for (int k = 0; k < links && n - at >= 2; ++k) {
      int a = at + static_cast<int>(rng() % (n - at)), b = at + static_cast<int>(rng() % (n - at));
      s.AddLink(NodeId{static_cast<std::uint64_t>(a) * stride + 5},
                NodeId{static_cast<std::uint64_t>(b) * stride + 5})
          .ok();  // self-links and repeats are refused: fine
    }
    cases.push_back({"random " + std::to_string(round), std::move(s)});
  }
  for (const NamedSkeleton& ns : cases) {
    BranchCounts want;
    for (const Branch& b : Branches(ns.skeleton)) {
      switch (b.kind) {
        case BranchKind::kLeafEnding: ++want.leaf_ending; break;
        case BranchKind::kInternal: ++want.internal; break;
        case BranchKind::kLooping: ++want.looping; break;
        case BranchKind::kRing: ++want.ring; break;
      }
    }
    BranchCounts got = CountBranches(ns.skeleton);
    EXPECT_EQ(got.leaf_ending, want.leaf_ending) << ns.name;
    EXPECT_EQ(got.internal, want.internal) << ns.name;
    EXPECT_EQ(got.looping, want.looping) << ns.name;
    EXPECT_EQ(got.ring, want.ring) << ns.name;
    EXPECT_EQ(CountComponents(ns.skeleton), Components(ns.skeleton).count) << ns.name;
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
