#include "skeletonlab/edit/connectivity.h"

#include <gtest/gtest.h>

#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;

Edit Unlink(std::uint64_t a, std::uint64_t b) {
  Edit e;
  e.removed_links.push_back(MakeLink(NodeId{a}, NodeId{b}));
  return e;
}

TEST(CheckNoSplitTest, CuttingATreeSplits) {
  Skeleton s = MakeChain(5);
  Status st = CheckNoSplit(s, Unlink(2, 3));
  EXPECT_CODE(st, kFailedPrecondition);
  EXPECT_EQ(st.reason(), "WOULD_SPLIT");
  EXPECT_EQ(st.nodes().size(), 2u);
}

TEST(CheckNoSplitTest, CuttingACycleDoesNot) {
  EXPECT_OK(CheckNoSplit(MakeRing(6), Unlink(2, 3)));
  EXPECT_OK(CheckNoSplit(MakeTheta(), Unlink(0, 2)));
  EXPECT_CODE(CheckNoSplit(MakeLasso(), Unlink(0, 4)), kFailedPrecondition);
}

TEST(CheckNoSplitTest, RemovingALeafDoesNot) {
  Skeleton s = MakeChain(3);
  Edit e = Unlink(1, 2);
  e.removed_nodes.push_back(s.Get(NodeId{2}));
  EXPECT_OK(CheckNoSplit(s, e));
}

TEST(CheckNoSplitTest, RemovingAJointWithABridgeDoesNot) {
  Skeleton s = MakeChain(3);
  Edit e = Unlink(0, 1);
  e.removed_links.push_back(MakeLink(NodeId{1}, NodeId{2}));
  e.removed_nodes.push_back(s.Get(NodeId{1}));
  EXPECT_CODE(CheckNoSplit(s, e), kFailedPrecondition);
  e.added_links.push_back(MakeLink(NodeId{0}, NodeId{2}));
  EXPECT_OK(CheckNoSplit(s, e));
}

TEST(CheckNoSplitTest, SeparateComponentsStaySeparate) {
  // Cutting in both components of a two-component skeleton, where each cut is
  // bridged, is fine; the two components were never connected.
  Skeleton s = MakeTwoComponents();
  Edit e = Unlink(0, 1);
  e.removed_links.push_back(MakeLink(NodeId{10}, NodeId{11}));
  e.added_links.push_back(MakeLink(NodeId{0}, NodeId{2}));
  e.added_links.push_back(MakeLink(NodeId{11}, NodeId{12}));
  EXPECT_OK(CheckNoSplit(s, e));
  Edit cut = Unlink(10, 13);
  cut.removed_links.push_back(MakeLink(NodeId{0}, NodeId{1}));
  EXPECT_CODE(CheckNoSplit(s, cut), kFailedPrecondition);
}

TEST(CheckNoSplitTest, LocalCutInALargeTreeIsCheap) {
  Skeleton s = MakeRandomTree(200000, 11);
  // Cut off a leaf's link: the small side is one node.
  NodeId leaf{0};
  s.ForEachNode([&](const Node& n) {
    if (s.Degree(n.id) == 1) leaf = n.id;
  });
  Edit e;
  e.removed_links.push_back(MakeLink(leaf, s.Neighbors(leaf)[0]));
  EXPECT_CODE(CheckNoSplit(s, e), kFailedPrecondition);
}

}  // namespace
}  // namespace skeletonlab
