#include "skeletonlab/ops/add_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/validate.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::AddNode;
using ops::AddNodeParams;

TEST(AddNodeTest, AddsALeafLinkedToTheAnchorWithTheAnchorsRadius) {
  Skeleton s = MakeChain(3);
  AddNodeParams p;
  p.anchor = NodeId{2};
  p.position = Vec3(3, 1, 0);
  StatusOr<OpResult> r = AddNode(s, p);
  ASSERT_OK(r);
  const Edit& e = r->edit;
  EXPECT_EQ(e.added_nodes, std::vector<Node>{MakeNode(3, Vec3(3, 1, 0), 0.25)});
  EXPECT_EQ(e.added_links, std::vector<Link>{L(2, 3)});
  EXPECT_TRUE(e.removed_nodes.empty());
  EXPECT_TRUE(e.removed_links.empty());
  EXPECT_TRUE(e.changed_nodes.empty());
  EXPECT_EQ(e.next_id, NodeId{4});
  EXPECT_EQ(r->report.nodes, Ids({3}));
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, e, &after));
  EXPECT_EQ(after.Degree(NodeId{2}), 2u);
}

TEST(AddNodeTest, UsesTheGivenRadius) {
  Skeleton s = MakeChain(2);
  AddNodeParams p;
  p.anchor = NodeId{0};
  p.position = Vec3(-1, 0, 0);
  p.radius = 0.75;
  StatusOr<OpResult> r = AddNode(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_nodes, std::vector<Node>{MakeNode(2, Vec3(-1, 0, 0), 0.75)});
}

TEST(AddNodeTest, NeverReusesAnId) {
  Skeleton s = MakeChain(3);
  s.ReserveIdsBelow(NodeId{10});  // ids 3..9 were given before and deleted
  AddNodeParams p;
  p.anchor = NodeId{1};
  p.position = Vec3(1, 1, 0);
  StatusOr<OpResult> r = AddNode(s, p);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.added_nodes.size(), 1u);
  EXPECT_EQ(r->edit.added_nodes[0].id, NodeId{10});
  EXPECT_EQ(r->edit.next_id, NodeId{11});
}

TEST(AddNodeTest, FirstNodeOfAnEmptyDocumentNeedsNoAnchor) {
  Skeleton s;
  AddNodeParams p;
  p.position = Vec3(1, 2, 3);
  p.radius = 0.5;
  StatusOr<OpResult> r = AddNode(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_nodes, std::vector<Node>{MakeNode(0, Vec3(1, 2, 3), 0.5)});
  EXPECT_TRUE(r->edit.added_links.empty());
  // The one edit allowed to create a component (ApplyValidateUndo forbids that),
  // so apply, validate and undo by hand.
  Skeleton after = Applied(s, r->edit);
  EXPECT_OK(Validate(after));
  EXPECT_EQ(after.NodeCount(), 1u);
  ASSERT_OK(Apply(Inverse(r->edit), &after));
  EXPECT_TRUE(after.empty());
}

TEST(AddNodeTest, RefusesAMissingAnchorInANonEmptyDocument) {
  Skeleton s = MakeChain(2);
  AddNodeParams p;
  p.position = Vec3(5, 5, 5);
  p.radius = 0.5;
  StatusOr<OpResult> r = AddNode(s, p);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "NOT_EMPTY");
}

TEST(AddNodeTest, RefusesAFirstNodeWithoutARadius) {
  Skeleton s;
  AddNodeParams p;
  StatusOr<OpResult> r = AddNode(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "MISSING_RADIUS");
}

TEST(AddNodeTest, RefusesAnUnknownAnchor) {
  Skeleton s = MakeChain(2);
  AddNodeParams p;
  p.anchor = NodeId{99};
  StatusOr<OpResult> r = AddNode(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({99}));
}

TEST(AddNodeTest, RefusesMalformedValues) {
  Skeleton s = MakeChain(2);
  AddNodeParams p;
  p.anchor = NodeId{1};
  p.position = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_CODE(AddNode(s, p), kInvalidArgument);
  p.position = Vec3(2, 0, 0);
  p.radius = -0.1;
  StatusOr<OpResult> r = AddNode(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "NEGATIVE_RADIUS");
  p.radius = std::numeric_limits<double>::infinity();
  EXPECT_CODE(AddNode(s, p), kInvalidArgument);
}

TEST(AddNodeTest, AnchorThatStopsBeingAJointLosesItsArticulation) {
  Skeleton s = MakeHuman();  // node 4 is the left elbow, an articulation
  AddNodeParams p;
  p.anchor = NodeId{4};
  p.position = Vec3(-2, 4, 0);
  StatusOr<OpResult> r = AddNode(s, p);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].before.id, NodeId{4});
  EXPECT_TRUE(r->edit.changed_nodes[0].before.articulation);
  EXPECT_FALSE(r->edit.changed_nodes[0].after.articulation);
  EXPECT_EQ(r->edit.added_nodes[0].radius, 0.25);
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(AddNodeTest, ApplyValidateUndoOnEveryAnchorOfEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::size_t before = s.NodeCount();
    s.ForEachNode([&](const Node& n) {
      AddNodeParams p;
      p.anchor = n.id;
      p.position = n.position + Vec3(0.5, -0.25, 1);
      StatusOr<OpResult> r = AddNode(s, p);
      ASSERT_OK(r);
      Skeleton after;
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after))
          << named.name << " anchor " << ToString(n.id);
      EXPECT_EQ(after.NodeCount(), before + 1);
    });
  }
}

}  // namespace
}  // namespace skeletonlab
