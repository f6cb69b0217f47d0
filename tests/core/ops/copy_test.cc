#include "skeletonlab/ops/copy.h"

#include <gtest/gtest.h>

#include <limits>

#include "node_ops_test_util.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::Clipboard;
using ops::Copy;
using ops::CopyParams;
using ops::ValidateClipboard;

TEST(CopyTest, StoresTheInducedSubgraphAndTheSource) {
  Skeleton s = MakeHuman();
  StatusOr<Clipboard> c = Copy(s, {Ids({5, 3, 4}), NodeId{3}});
  ASSERT_OK(c);
  EXPECT_EQ(c->nodes, (std::vector<Node>{MakeNode(3, Vec3(-1, 5, 0), 0.3),
                                         MakeNode(4, Vec3(-2, 5, 0), 0.25, true),
                                         MakeNode(5, Vec3(-3, 5, 0), 0.2)}));
  EXPECT_EQ(c->links, (std::vector<Link>{L(3, 4), L(4, 5)}));
  EXPECT_EQ(c->source, NodeId{3});
  EXPECT_OK(ValidateClipboard(*c));
}

TEST(CopyTest, KeepsEveryLinkAmongTheCopiedNodes) {
  Skeleton s = MakeTheta();
  StatusOr<Clipboard> c = Copy(s, {Ids({0, 2, 1, 3, 4}), NodeId{2}});
  ASSERT_OK(c);
  EXPECT_EQ(c->links, (std::vector<Link>{L(0, 2), L(0, 3), L(1, 2), L(1, 4), L(3, 4)}));
}

TEST(CopyTest, RefusesNodesThatAreNotConnectedAmongThemselves) {
  Skeleton s = MakeChain(7);
  StatusOr<Clipboard> c = Copy(s, {Ids({0, 1, 3, 4}), NodeId{0}});
  EXPECT_CODE(c, kFailedPrecondition);
  EXPECT_EQ(c.status().reason(), "NOT_CONNECTED");
  EXPECT_EQ(c.status().nodes(), Ids({3, 4}));
}

TEST(CopyTest, RefusesASourceThatIsNotCopied) {
  Skeleton s = MakeChain(3);
  StatusOr<Clipboard> c = Copy(s, {Ids({0, 1}), NodeId{2}});
  EXPECT_CODE(c, kInvalidArgument);
  EXPECT_EQ(c.status().reason(), "SOURCE_NOT_COPIED");
  EXPECT_EQ(c.status().nodes(), Ids({2}));
}

TEST(CopyTest, RefusesBadNodeLists) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(Copy(s, {{}, NodeId{0}}), kInvalidArgument);
  EXPECT_CODE(Copy(s, {Ids({0, 0}), NodeId{0}}), kInvalidArgument);
  StatusOr<Clipboard> c = Copy(s, {Ids({0, 9}), NodeId{0}});
  EXPECT_CODE(c, kNotFound);
  EXPECT_EQ(c.status().nodes(), Ids({9}));
}

TEST(CopyTest, ValidateClipboardRefusesWhatCopyCannotMake) {
  Skeleton s = MakeChain(4);
  StatusOr<Clipboard> good = Copy(s, {Ids({1, 2, 3}), NodeId{2}});
  ASSERT_OK(good);
  auto expect_malformed = [](const Clipboard& c, const char* what) {
    Status st = ValidateClipboard(c);
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << what << ": " << st.ToString();
  };
  expect_malformed(Clipboard{}, "empty");
  Clipboard c = *good;
  c.nodes.push_back(c.nodes[0]);
  expect_malformed(c, "repeated node");
  c = *good;
  c.nodes[1].position.x() = std::numeric_limits<double>::quiet_NaN();
  expect_malformed(c, "non-finite position");
  c = *good;
  c.nodes[1].radius = -1;
  expect_malformed(c, "negative radius");
  c = *good;
  c.source = NodeId{0};
  expect_malformed(c, "missing source");
  c = *good;
  c.links.push_back(L(3, 7));
  expect_malformed(c, "link to a missing node");
  c = *good;
  c.links.push_back(Link{NodeId{3}, NodeId{3}});
  expect_malformed(c, "self-link");
  c = *good;
  c.links.push_back(Link{NodeId{3}, NodeId{1}});
  expect_malformed(c, "unordered link");
  c = *good;
  c.links.push_back(L(1, 2));
  expect_malformed(c, "repeated link");
  c = *good;
  c.links.pop_back();
  Status apart = ValidateClipboard(c);
  EXPECT_CODE(apart, kInvalidArgument);
  EXPECT_EQ(apart.nodes(), Ids({3}));
}

TEST(CopyTest, EveryConnectedNeighbourhoodOfEveryTestSkeletonGivesAValidClipboard) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    for (NodeId centre : SpreadIds(s, 12)) {
      std::vector<NodeId> nodes{centre};
      for (NodeId n : s.Neighbors(centre)) nodes.push_back(n);
      StatusOr<Clipboard> c = Copy(s, {nodes, centre});
      ASSERT_OK(c);
      EXPECT_OK(ValidateClipboard(*c));
      EXPECT_EQ(c->nodes.size(), nodes.size());
      EXPECT_GE(c->links.size(), nodes.size() - 1) << named.name;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
