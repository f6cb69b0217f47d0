#include "skeletonlab/ops/midpoint.h"

#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::Midpoint;
using ops::MidpointParams;

TEST(MidpointTest, InsertsANodeHalfwayAndReplacesTheLink) {
  Skeleton s = MakeHuman();  // 0 (0, 7, 0) r 0.6 - 1 (0, 6, 0) r 0.4
  StatusOr<OpResult> r = Midpoint(s, {NodeId{1}, NodeId{0}});
  ASSERT_OK(r);
  const Edit& e = r->edit;
  EXPECT_EQ(e.added_nodes, std::vector<Node>{MakeNode(17, Vec3(0, 6.5, 0), 0.5 * (0.6 + 0.4))});
  EXPECT_EQ(e.removed_links, std::vector<Link>{L(0, 1)});
  EXPECT_EQ(e.added_links, (std::vector<Link>{L(0, 17), L(1, 17)}));
  EXPECT_TRUE(e.changed_nodes.empty());
  EXPECT_EQ(e.next_id, NodeId{18});
  EXPECT_EQ(r->report.nodes, Ids({17}));
  EXPECT_TRUE(ApplyValidateUndo(s, e));
}

TEST(MidpointTest, KeepsTheArticulationOfItsEnds) {
  Skeleton s = MakeHuman();  // 4 is an articulation
  StatusOr<OpResult> r = Midpoint(s, {NodeId{4}, NodeId{5}});
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.changed_nodes.empty());
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(after.Get(NodeId{4}).articulation);
  EXPECT_EQ(after.Get(NodeId{17}).position, Vec3(-2.5, 5, 0));
  EXPECT_DOUBLE_EQ(after.Get(NodeId{17}).radius, 0.225);
}

TEST(MidpointTest, RefusesTheSameNodeTwice) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Midpoint(s, {NodeId{1}, NodeId{1}});
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "SAME_NODE");
  EXPECT_EQ(r.status().nodes(), Ids({1}));
}

TEST(MidpointTest, RefusesNodesThatAreNotLinked) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Midpoint(s, {NodeId{0}, NodeId{2}});
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NOT_LINKED");
  EXPECT_EQ(r.status().nodes(), Ids({0, 2}));
}

TEST(MidpointTest, RefusesUnknownNodes) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Midpoint(s, {NodeId{2}, NodeId{3}});
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({3}));
}

TEST(MidpointTest, ApplyValidateUndoOnEveryLinkOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    for (const Link& l : s.SortedLinks()) {
      StatusOr<OpResult> r = Midpoint(s, {l.a, l.b});
      ASSERT_OK(r);
      Skeleton after;
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after)) << named.name << " " << ToString(l);
      EXPECT_EQ(after.LinkCount(), s.LinkCount() + 1);
    }
  }
}

}  // namespace
}  // namespace skeletonlab
