#include "skeletonlab/graph/skeleton.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>
#include <vector>

#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using testing::MakeChain;

// The id index (open addressing, deletion by backward shift) against a plain
// set, under many random additions and removals of ids anywhere in 64 bits,
// clustered ones (long probe runs) among them.
TEST(SkeletonTest, TheIdIndexFindsExactlyTheNodesPresent) {
  std::mt19937_64 rng(11);
  Skeleton s;
  std::set<std::uint64_t> model;
  std::vector<std::uint64_t> pool = {0, 1, std::numeric_limits<std::uint64_t>::max(),
                                     std::numeric_limits<std::uint64_t>::max() - 1};
  for (int i = 0; i < 400; ++i) pool.push_back(rng());
  for (std::uint64_t i = 0; i < 400; ++i) pool.push_back(1000 + i);  // a dense run
  for (int step = 0; step < 20000; ++step) {
    std::uint64_t id = pool[rng() % pool.size()];
    NodeId n{id};
    if (model.count(id)) {
      ASSERT_TRUE(s.Contains(n));
      if (rng() % 2) {
        s.RemoveNode(n);
        model.erase(id);
      }
    } else {
      ASSERT_FALSE(s.Contains(n)) << id;
      EXPECT_EQ(s.Find(n), nullptr);
      Node node;
      node.id = n;
      node.radius = static_cast<double>(id % 7);
      ASSERT_TRUE(s.AddNode(node).ok());
      model.insert(id);
    }
    ASSERT_EQ(s.NodeCount(), model.size());
    if (step % 997 == 0) {
      for (std::uint64_t p : pool) {
        ASSERT_EQ(s.Contains(NodeId{p}), model.count(p) == 1) << p;
        if (model.count(p)) {
          EXPECT_EQ(s.Get(NodeId{p}).id, NodeId{p});
          EXPECT_EQ(s.Get(NodeId{p}).radius, static_cast<double>(p % 7));
        }
      }
    }
  }
  // A copy keeps the index.
  Skeleton copy = s;
  for (std::uint64_t p : pool) EXPECT_EQ(copy.Contains(NodeId{p}), model.count(p) == 1) << p;
}

TEST(SkeletonTest, AddNewNodeGivesIncreasingIdsThatAreNeverReused) {
  Skeleton s;
  NodeId a = s.AddNewNode(Vec3(0, 0, 0), 1);
  NodeId b = s.AddNewNode(Vec3(1, 0, 0), 1);
  EXPECT_EQ(a, NodeId{0});
  EXPECT_EQ(b, NodeId{1});
  s.RemoveNode(b);
  NodeId c = s.AddNewNode(Vec3(2, 0, 0), 1);
  EXPECT_EQ(c, NodeId{2});
  EXPECT_EQ(s.next_id(), NodeId{3});
}

TEST(SkeletonTest, ExplicitIdsRaiseNextId) {
  Skeleton s;
  Node n;
  n.id = NodeId{41};
  ASSERT_OK(s.AddNode(n));
  EXPECT_EQ(s.next_id(), NodeId{42});
  EXPECT_CODE(s.AddNode(n), kAlreadyExists);
  s.ReserveIdsBelow(NodeId{10});
  EXPECT_EQ(s.next_id(), NodeId{42});
}

TEST(SkeletonTest, RejectsNonFiniteAndNegativeValues) {
  Skeleton s;
  Node n;
  n.position = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_CODE(s.AddNode(n), kInvalidArgument);
  n.position = Vec3::Zero();
  n.radius = -1;
  EXPECT_CODE(s.AddNode(n), kInvalidArgument);
  n.radius = std::numeric_limits<double>::infinity();
  EXPECT_CODE(s.AddNode(n), kInvalidArgument);
  EXPECT_TRUE(s.empty());
}

TEST(SkeletonTest, LinksAreSymmetricAndChecked) {
  Skeleton s = MakeChain(3);
  EXPECT_TRUE(s.HasLink(NodeId{0}, NodeId{1}));
  EXPECT_TRUE(s.HasLink(NodeId{1}, NodeId{0}));
  EXPECT_FALSE(s.HasLink(NodeId{0}, NodeId{2}));
  EXPECT_FALSE(s.HasLink(NodeId{0}, NodeId{99}));
  EXPECT_EQ(s.LinkCount(), 2u);
  EXPECT_CODE(s.AddLink(NodeId{0}, NodeId{1}), kAlreadyExists);
  EXPECT_CODE(s.AddLink(NodeId{0}, NodeId{0}), kInvalidArgument);
  EXPECT_CODE(s.AddLink(NodeId{0}, NodeId{9}), kNotFound);
  EXPECT_CODE(s.RemoveLink(NodeId{0}, NodeId{2}), kNotFound);
  ASSERT_OK(s.RemoveLink(NodeId{1}, NodeId{0}));
  EXPECT_EQ(s.LinkCount(), 1u);
  EXPECT_EQ(s.Degree(NodeId{1}), 1u);
}

TEST(SkeletonTest, NeighborListGrowsPastInlineCapacity) {
  Skeleton s;
  NodeId c = s.AddNewNode(Vec3::Zero(), 1);
  for (int i = 0; i < 20; ++i) ASSERT_OK(s.AddLink(c, s.AddNewNode(Vec3(i, 1, 0), 1)));
  EXPECT_EQ(s.Degree(c), 20u);
  Skeleton copy = s;
  EXPECT_TRUE(copy == s);
  for (int i = 1; i <= 20; i += 2) ASSERT_OK(copy.RemoveLink(c, NodeId{std::uint64_t(i)}));
  EXPECT_EQ(copy.Degree(c), 10u);
  EXPECT_FALSE(copy == s);
  Skeleton moved = std::move(copy);
  EXPECT_EQ(moved.Degree(c), 10u);
}

TEST(SkeletonTest, EqualityIgnoresInsertionOrder) {
  Skeleton a = MakeChain(4);
  Skeleton b;
  for (std::uint64_t i : {3, 1, 0, 2}) {
    Node n = a.Get(NodeId{i});
    ASSERT_OK(b.AddNode(n));
  }
  ASSERT_OK(b.AddLink(NodeId{2}, NodeId{3}));
  ASSERT_OK(b.AddLink(NodeId{1}, NodeId{0}));
  ASSERT_OK(b.AddLink(NodeId{1}, NodeId{2}));
  EXPECT_TRUE(a == b) << Skeleton::Describe(a, b);
  Node changed = b.Get(NodeId{2});
  changed.radius += 1e-12;
  b.SetNode(changed);
  EXPECT_FALSE(a == b);
}

TEST(SkeletonTest, SlotsAreReusedButIdsAreNot) {
  Skeleton s = MakeChain(3);
  ASSERT_OK(s.RemoveLink(NodeId{1}, NodeId{2}));
  s.RemoveNode(NodeId{2});
  EXPECT_FALSE(s.Contains(NodeId{2}));
  NodeId n = s.AddNewNode(Vec3(5, 5, 5), 2);
  EXPECT_EQ(n, NodeId{3});
  EXPECT_EQ(s.Get(n).position, Vec3(5, 5, 5));
  EXPECT_EQ(s.SortedIds(), (std::vector<NodeId>{NodeId{0}, NodeId{1}, NodeId{3}}));
}

}  // namespace
}  // namespace skeletonlab
