#include "skeletonlab/ops/remove_nodes.h"

#include <gtest/gtest.h>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::BranchingPolicy;
using ops::RemoveNodes;
using ops::RemoveNodesParams;

RemoveNodesParams Params(std::vector<NodeId> nodes,
                         BranchingPolicy policy = BranchingPolicy::Detach()) {
  RemoveNodesParams p;
  p.nodes = std::move(nodes);
  p.branching = policy;
  return p;
}

std::vector<NodeId> RemovedIds(const Edit& e) {
  std::vector<NodeId> out;
  for (const Node& n : e.removed_nodes) out.push_back(n.id);
  return out;
}

// Branching node 0 joined to branching nodes 1 and 2, with a leaf 3; 1 has
// leaves 4 and 5, 2 has leaves 6 and 7. Removing 0 with DETACH splits 1 from 2.
Skeleton Bridge() {
  return Build({{0, 0, 0, 0, 0.5},
                {1, -2, 0, 0, 0.4},
                {2, 2, 0, 0, 0.4},
                {3, 0, 1, 0, 0.2},
                {4, -3, 1, 0, 0.2},
                {5, -3, -1, 0, 0.2},
                {6, 3, 1, 0, 0.2},
                {7, 3, -1, 0, 0.2}},
               {{0, 1}, {0, 2}, {0, 3}, {1, 4}, {1, 5}, {2, 6}, {2, 7}});
}

TEST(RemoveNodesTest, RemovesALeaf) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({2})));
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.removed_nodes, std::vector<Node>{MakeNode(2, Vec3(2, 0, 0), 0.25)});
  EXPECT_EQ(r->edit.removed_links, std::vector<Link>{L(1, 2)});
  EXPECT_TRUE(r->edit.added_links.empty());
  EXPECT_EQ(r->report.nodes, Ids({2}));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveNodesTest, LeafNextToAnArticulationClearsItsFlag) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({5})));  // the left hand; elbow 4 becomes a leaf
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after, MakeNode(4, Vec3(-2, 5, 0), 0.25, false));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveNodesTest, RemovesAJointAndLinksItsNeighbours) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({1})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({1}));
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{L(0, 1), L(1, 2)}));
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(0, 2)});
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveNodesTest, JointOfATriangleDoesNotDuplicateALink) {
  Skeleton s = MakeRing(3);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0})));
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{L(0, 1), L(0, 2)}));
  EXPECT_TRUE(r->edit.added_links.empty());
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.SortedLinks(), std::vector<Link>{L(1, 2)});
}

TEST(RemoveNodesTest, RemovesAnIsolatedNode) {
  Skeleton s = Build({{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}, {2, 2, 0, 0, 1}}, {{0, 1}});
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({2})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({2}));
  EXPECT_TRUE(r->edit.removed_links.empty());
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveNodesTest, DetachRemovesEveryLeafEndingBranchWhole) {
  Skeleton s = MakeHuman();  // shoulders 2: head 1-0, arms 3-4-5 and 6-7-8, spine 9 to pelvis 10
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({2})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{L(0, 1), L(1, 2), L(2, 3), L(2, 6), L(2, 9),
                                                      L(3, 4), L(4, 5), L(6, 7), L(7, 8)}));
  EXPECT_TRUE(r->edit.added_links.empty());
  EXPECT_EQ(r->report.nodes.size(), 9u);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.SortedIds(), Ids({9, 10, 11, 12, 13, 14, 15, 16}));
  EXPECT_EQ(after.Degree(NodeId{9}), 1u);  // the spine is now leaf-ending
}

TEST(RemoveNodesTest, DetachKeepsInternalBranches) {
  Skeleton s = MakeTheta();  // 0 and 1 joined by 0-2-1, 0-3-4-1, 0-5-6-7-1
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({0}));
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{L(0, 2), L(0, 3), L(0, 5)}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(CountKinds(after).leaf, 3u);
}

TEST(RemoveNodesTest, DetachKeepsALoopingBranchAsAChain) {
  Skeleton s = MakeLasso();  // loop 0-1-2-3-0, tail 0-4-5
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({0, 4, 5}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.SortedLinks(), (std::vector<Link>{L(1, 2), L(2, 3)}));
}

TEST(RemoveNodesTest, RefusesWhenSkeletonWouldSplit) {
  Skeleton s = Bridge();
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0})));
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "WOULD_SPLIT");
  EXPECT_NE(r.status().message().find("TRANSFER"), std::string::npos) << r.status().message();
  EXPECT_EQ(r.status().nodes(), Ids({0, 1, 2}));
  // The message says "would split" once, and names the nodes torn apart.
  const std::string& m = r.status().message();
  EXPECT_EQ(m.find("split"), m.rfind("split")) << m;
  EXPECT_NE(m.find("(nodes 1 and 2 would be disconnected)"), std::string::npos) << m;
}

TEST(RemoveNodesTest, RefusesWhenALoopWouldBeLeftApart) {
  // Loop 0-1-2-3-0 and an internal branch 0-4 to a branching node 4 with leaves 5, 6.
  Skeleton s = Build({{0, 0, 0, 0, 0.3},
                      {1, 1, 1, 0, 0.2},
                      {2, 2, 0, 0, 0.2},
                      {3, 1, -1, 0, 0.2},
                      {4, -1, 0, 0, 0.3},
                      {5, -2, 1, 0, 0.2},
                      {6, -2, -1, 0, 0.2}},
                     {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {4, 5}, {4, 6}});
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0})));
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "WOULD_SPLIT");
  EXPECT_EQ(r.status().nodes().front(), NodeId{0});
}

TEST(RemoveNodesTest, TransferMovesEveryLinkToTheChosenNeighbour) {
  Skeleton s = Bridge();
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0}), BranchingPolicy::Transfer(NodeId{1})));
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.removed_nodes, std::vector<Node>{MakeNode(0, Vec3(0, 0, 0), 0.5)});
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{L(0, 1), L(0, 2), L(0, 3)}));
  EXPECT_EQ(r->edit.added_links, (std::vector<Link>{L(1, 2), L(1, 3)}));
  EXPECT_TRUE(r->edit.changed_nodes.empty());  // 1 keeps its position and radius
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Degree(NodeId{1}), 4u);
}

TEST(RemoveNodesTest, TransferDoesNotDuplicateALinkTheNeighbourHas) {
  // Branching node 0 with neighbours 1, 2, 3, and 1 already linked to 2.
  Skeleton s = Build({{0, 0, 0, 0, 0.5}, {1, 1, 0, 0, 0.2}, {2, 0, 1, 0, 0.2}, {3, -1, 0, 0, 0.2}},
                     {{0, 1}, {0, 2}, {0, 3}, {1, 2}});
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0}), BranchingPolicy::Transfer(NodeId{1})));
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(1, 3)});
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.SortedLinks(), (std::vector<Link>{L(1, 2), L(1, 3)}));
}

TEST(RemoveNodesTest, TransferRefusesANodeThatIsNotANeighbour) {
  Skeleton s = Bridge();
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0}), BranchingPolicy::Transfer(NodeId{4})));
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NOT_A_NEIGHBOR");
  EXPECT_EQ(r.status().nodes(), Ids({0, 4}));
  r = RemoveNodes(s, Params(Ids({0}), BranchingPolicy::Transfer(NodeId{0})));
  EXPECT_CODE(r, kFailedPrecondition);
  r = RemoveNodes(s, Params(Ids({0}), BranchingPolicy::Transfer(NodeId{40})));
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({40}));
}

TEST(RemoveNodesTest, TransferDoesNotConcernLeavesAndJoints) {
  Skeleton s = MakeChain(4);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({1, 3}), BranchingPolicy::Transfer(NodeId{0})));
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(0, 2)});
}

TEST(RemoveNodesTest, SeveralNodesAreASequenceOfSingleRemovals) {
  Skeleton s = MakeChain(7);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({2, 3})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({2, 3}));
  EXPECT_EQ(r->edit.removed_links, (std::vector<Link>{L(1, 2), L(2, 3), L(3, 4)}));
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(1, 4)});
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveNodesTest, KindIsTakenAtEachStepOfTheSequence) {
  // In the star, 0 is branching; once two arms are gone it is a joint and its
  // removal links the two remaining arm ends.
  Skeleton s = MakeStar(4, 1);  // 0 with leaves 1, 2, 3, 4
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({1, 2, 0})));
  ASSERT_OK(r);
  EXPECT_EQ(RemovedIds(r->edit), Ids({0, 1, 2}));
  EXPECT_EQ(r->edit.added_links, std::vector<Link>{L(3, 4)});
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(RemoveNodesTest, NodesAlreadyRemovedByAnEarlierStepAreSkipped) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> alone = RemoveNodes(s, Params(Ids({2})));
  StatusOr<OpResult> with_arm = RemoveNodes(s, Params(Ids({2, 5, 4})));
  ASSERT_OK(alone);
  ASSERT_OK(with_arm);
  EXPECT_EQ(alone->edit, with_arm->edit);
}

TEST(RemoveNodesTest, SequenceIsCheckedForSplitsAsAWhole) {
  // Detaching 0 alone splits 1 from 2; removing 2's side as well leaves one piece.
  Skeleton s = Bridge();
  EXPECT_CODE(RemoveNodes(s, Params(Ids({0, 2}))), kFailedPrecondition);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0, 2, 6, 7})));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.SortedIds(), Ids({1, 4, 5}));
}

TEST(RemoveNodesTest, AFailingStepLeavesNothingHalfDone) {
  Skeleton s = Bridge();
  // Step one (leaf 4) is fine, step two fails: the whole removal is refused.
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({4, 0}), BranchingPolicy::Transfer(NodeId{5})));
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().nodes(), Ids({0, 5}));
}

TEST(RemoveNodesTest, RemovingEverythingIsAllowed) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = RemoveNodes(s, Params(Ids({0, 1, 2})));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(after.empty());
}

TEST(RemoveNodesTest, RefusesBadNodeLists) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(RemoveNodes(s, Params({})), kInvalidArgument);
  StatusOr<OpResult> dup = RemoveNodes(s, Params(Ids({1, 1})));
  EXPECT_CODE(dup, kInvalidArgument);
  EXPECT_EQ(dup.status().nodes(), Ids({1}));
  StatusOr<OpResult> unknown = RemoveNodes(s, Params(Ids({1, 5, 6})));
  EXPECT_CODE(unknown, kNotFound);
  EXPECT_EQ(unknown.status().nodes(), Ids({5, 6}));
}

TEST(RemoveNodesTest, EditOfALeafOrJointRemovalDoesNotGrowWithTheSkeleton) {
  Skeleton big = MakeChain(200000);
  StatusOr<OpResult> leaf = RemoveNodes(big, Params(Ids({199999})));
  ASSERT_OK(leaf);
  EXPECT_EQ(leaf->edit.size(), 2u);
  StatusOr<OpResult> joint = RemoveNodes(big, Params(Ids({100000})));
  ASSERT_OK(joint);
  EXPECT_EQ(joint->edit.size(), 4u);  // one node, two links removed, one added
}

TEST(RemoveNodesTest, ApplyValidateUndoOnEveryNodeOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    s.ForEachNode([&](const Node& n) {
      StatusOr<OpResult> detach = RemoveNodes(s, Params({n.id}));
      if (detach.ok()) {
        EXPECT_TRUE(ApplyValidateUndo(s, detach->edit)) << named.name << " " << ToString(n.id);
      } else {
        // Only a branching node can split the skeleton.
        EXPECT_EQ(detach.status().reason(), "WOULD_SPLIT") << detach.status().ToString();
        EXPECT_EQ(KindOf(s, n.id), NodeKind::kBranching) << named.name << " " << ToString(n.id);
      }
      if (KindOf(s, n.id) != NodeKind::kBranching) return;
      for (NodeId to : s.Neighbors(n.id)) {
        StatusOr<OpResult> transfer = RemoveNodes(s, Params({n.id}, BranchingPolicy::Transfer(to)));
        ASSERT_OK(transfer);
        EXPECT_TRUE(ApplyValidateUndo(s, transfer->edit)) << named.name << " " << ToString(n.id);
      }
    });
    std::vector<NodeId> some = SpreadIds(s, 6);
    StatusOr<OpResult> many = RemoveNodes(s, Params(some));
    if (many.ok()) {
      EXPECT_TRUE(ApplyValidateUndo(s, many->edit)) << named.name;
    } else {
      EXPECT_EQ(many.status().reason(), "WOULD_SPLIT");
    }
  }
}

}  // namespace
}  // namespace skeletonlab
