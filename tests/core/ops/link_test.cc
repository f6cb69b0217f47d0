#include "skeletonlab/ops/link.h"

#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::LinkNodes;

TEST(LinkTest, CreatesALink) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = LinkNodes(s, {NodeId{2}, NodeId{0}});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(0, 2)});
  EXPECT_EQ(r->edit.size(), 1u);
  EXPECT_EQ(r->report.nodes, Ids({2, 0}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountBranches(after).ring, 1u);
}

TEST(LinkTest, JoinsTwoComponents) {
  Skeleton s = MakeTwoComponents();
  StatusOr<OpResult> r = LinkNodes(s, {NodeId{0}, NodeId{12}});
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountComponents(after), 1u);
}

TEST(LinkTest, ClearsTheFlagsOfArticulationsThatStopBeingJoints) {
  Skeleton s = MakeHuman();  // elbows 4 and 7 are articulations
  StatusOr<OpResult> r = LinkNodes(s, {NodeId{4}, NodeId{7}});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 2u);
  EXPECT_EQ(r->edit.changed_nodes[0].after, MakeNode(4, Vec3(-2, 5, 0), 0.25, false));
  EXPECT_EQ(r->edit.changed_nodes[1].after, MakeNode(7, Vec3(2, 5, 0), 0.25, false));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(LinkTest, RefusesLinkedNodes) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = LinkNodes(s, {NodeId{0}, NodeId{1}});
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "ALREADY_LINKED");
  EXPECT_EQ(r.status().nodes(), Ids({0, 1}));
}

TEST(LinkTest, RefusesTheSameNodeAndUnknownNodes) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> same = LinkNodes(s, {NodeId{2}, NodeId{2}});
  EXPECT_CODE(same, kInvalidArgument);
  EXPECT_EQ(same.status().nodes(), Ids({2}));
  StatusOr<OpResult> unknown = LinkNodes(s, {NodeId{3}, NodeId{4}});
  EXPECT_CODE(unknown, kNotFound);
  EXPECT_EQ(unknown.status().nodes(), Ids({3, 4}));
}

TEST(LinkTest, ApplyValidateUndoOnPairsOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::vector<NodeId> ids = SpreadIds(s, 16);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = i + 1; j < ids.size(); ++j) {
        if (s.HasLink(ids[i], ids[j])) continue;
        StatusOr<OpResult> r = LinkNodes(s, {ids[i], ids[j]});
        ASSERT_OK(r);
        EXPECT_TRUE(ApplyValidateUndo(s, r->edit))
            << named.name << " " << ToString(ids[i]) << "-" << ToString(ids[j]);
      }
  }
}

}  // namespace
}  // namespace skeletonlab
