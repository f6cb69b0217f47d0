#include "skeletonlab/doc/clipboard.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "skeletonlab/graph/skeleton.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

// A stand-in for the copy operation's value: the copied subgraph and its source.
struct Copied {
  Skeleton nodes;
  NodeId source{};
};

TEST(ClipboardTest, OneClipboardPerUser) {
  ClipboardStore<Copied> store;
  EXPECT_EQ(store.Get("alice"), nullptr);
  Status empty = store.Require("alice").status();
  EXPECT_EQ(empty.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(empty.reason(), "CLIPBOARD_EMPTY");

  store.Put("alice", Copied{testing::MakeChain(3), NodeId{0}});
  store.Put("bob", Copied{testing::MakeStar(3, 1), NodeId{2}});
  ASSERT_NE(store.Get("alice"), nullptr);
  EXPECT_EQ(store.Get("alice")->nodes.NodeCount(), 3u);
  EXPECT_EQ(store.Get("bob")->source, NodeId{2});
  EXPECT_EQ(store.size(), 2u);
  ASSERT_OK(store.Require("bob"));

  // A held value survives its replacement (a paste in progress keeps it).
  std::shared_ptr<const Copied> held = store.Get("alice");
  store.Put("alice", Copied{testing::MakeChain(5), NodeId{4}});
  EXPECT_EQ(held->nodes.NodeCount(), 3u);
  EXPECT_EQ(store.Get("alice")->nodes.NodeCount(), 5u);

  EXPECT_TRUE(store.Clear("alice"));
  EXPECT_FALSE(store.Clear("alice"));
  EXPECT_EQ(store.Get("alice"), nullptr);
  EXPECT_NE(store.Get("bob"), nullptr);
}

TEST(ClipboardTest, HoldsWhatCopyProduces) {
  UserClipboards store;
  ops::Clipboard c;
  Skeleton chain = testing::MakeChain(3);
  c.nodes = {chain.Get(NodeId{0}), chain.Get(NodeId{1})};
  c.links = {MakeLink(NodeId{0}, NodeId{1})};
  c.source = NodeId{1};
  store.Put("alice", c);
  StatusOr<std::shared_ptr<const ops::Clipboard>> got = store.Require("alice");
  ASSERT_OK(got);
  EXPECT_EQ((*got)->nodes, c.nodes);
  EXPECT_EQ((*got)->links, c.links);
  EXPECT_EQ((*got)->source, NodeId{1});
  EXPECT_EQ(store.Get("bob"), nullptr);
}

TEST(ClipboardTest, SafeFromSeveralThreads) {
  ClipboardStore<std::vector<int>> store;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&store, t] {
      std::string user = "user" + std::to_string(t % 2);
      for (int i = 0; i < 2000; ++i) {
        store.Put(user, std::vector<int>(8, i));
        auto v = store.Get(user);
        ASSERT_NE(v, nullptr);
        ASSERT_EQ(v->size(), 8u);
        ASSERT_EQ((*v)[0], (*v)[7]);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ((*store.Get("user0"))[0], 1999);
}

}  // namespace
}  // namespace skeletonlab
