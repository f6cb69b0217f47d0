#include "skeletonlab/ops/unlink.h"

#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::UnlinkNodes;

TEST(UnlinkTest, BreaksALinkOnACycle) {
  Skeleton s = MakeRing(8);
  StatusOr<OpResult> r = UnlinkNodes(s, {NodeId{1}, NodeId{0}});
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.removed_links, std::vector<Link>{L(0, 1)});
  EXPECT_EQ(r->edit.size(), 1u);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountKinds(after).leaf, 2u);
}

TEST(UnlinkTest, ClearsTheFlagOfANodeThatStopsBeingAJoint) {
  Skeleton s = MakeRing(5);
  s.SetNode(MakeNode(1, s.Get(NodeId{1}).position, 0.2, true));
  StatusOr<OpResult> r = UnlinkNodes(s, {NodeId{1}, NodeId{2}});
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_FALSE(r->edit.changed_nodes[0].after.articulation);
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(UnlinkTest, RefusesWhenSkeletonWouldSplit) {
  Skeleton s = MakeLasso();  // tail 0-4-5 hangs on the loop 0-1-2-3-0
  StatusOr<OpResult> r = UnlinkNodes(s, {NodeId{0}, NodeId{4}});
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "WOULD_SPLIT");
  EXPECT_EQ(r.status().nodes(), Ids({0, 4}));
  EXPECT_OK(UnlinkNodes(s, {NodeId{1}, NodeId{2}}));
}

TEST(UnlinkTest, RefusesASplitInsideOneComponentOfADisconnectedSkeleton) {
  Skeleton s = MakeTwoComponents();
  EXPECT_CODE(UnlinkNodes(s, {NodeId{0}, NodeId{1}}), kFailedPrecondition);
  EXPECT_CODE(UnlinkNodes(s, {NodeId{10}, NodeId{13}}), kFailedPrecondition);
}

TEST(UnlinkTest, RefusesNodesThatAreNotLinked) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = UnlinkNodes(s, {NodeId{0}, NodeId{2}});
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NOT_LINKED");
  EXPECT_EQ(r.status().nodes(), Ids({0, 2}));
}

TEST(UnlinkTest, RefusesTheSameNodeAndUnknownNodes) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(UnlinkNodes(s, {NodeId{0}, NodeId{0}}), kInvalidArgument);
  StatusOr<OpResult> r = UnlinkNodes(s, {NodeId{0}, NodeId{8}});
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({8}));
}

// Regression (docs/architecture.md, "The original tool's defects"): link
// deletion was not undoable in the original tool. Every link either unlinks
// (and undoes exactly) or is a bridge whose removal would add a component,
// checked here by brute force.
TEST(UnlinkTest, ApplyValidateUndoOnEveryLinkOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::size_t components = CountComponents(s);
    std::size_t unlinked = 0;
    for (const Link& l : s.SortedLinks()) {
      Skeleton cut = s;
      ASSERT_OK(cut.RemoveLink(l.a, l.b));
      bool bridge = CountComponents(cut) > components;
      StatusOr<OpResult> r = UnlinkNodes(s, {l.a, l.b});
      if (bridge) {
        EXPECT_CODE(r, kFailedPrecondition);
        EXPECT_EQ(r.status().reason(), "WOULD_SPLIT") << named.name << " " << ToString(l);
        continue;
      }
      ASSERT_OK(r);
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name << " " << ToString(l);
      ++unlinked;
    }
    if (CountLoops(s) == 0) {
      EXPECT_EQ(unlinked, 0u) << named.name;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
