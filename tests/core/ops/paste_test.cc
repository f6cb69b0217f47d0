#include "skeletonlab/ops/paste.h"

#include <gtest/gtest.h>

#include <cmath>

#include "node_ops_test_util.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::Clipboard;
using ops::Copy;
using ops::Paste;
using ops::PasteParams;
using ops::RotationSpec;

Clipboard CopyOf(const Skeleton& s, std::vector<NodeId> nodes, std::uint64_t source) {
  StatusOr<Clipboard> c = Copy(s, {std::move(nodes), NodeId{source}});
  EXPECT_OK(c);
  return c.ok() ? *c : Clipboard{};
}

// The left arm 3-4-5 (elbow 4 an articulation) pasted on the head 0 with the
// upper arm 3 as source: 3 merges into 0, 4 and 5 arrive as 17 and 18.
TEST(PasteTest, InsertsTheClipboardWithNewIdsAtTheDestination) {
  Skeleton s = MakeHuman();
  PasteParams p;
  p.clipboard = CopyOf(s, Ids({3, 4, 5}), 3);
  p.destination = NodeId{0};
  StatusOr<OpResult> r = Paste(s, p);
  ASSERT_OK(r);
  const Edit& e = r->edit;
  EXPECT_EQ(e.added_nodes, (std::vector<Node>{MakeNode(17, Vec3(-1, 7, 0), 0.25, true),
                                              MakeNode(18, Vec3(-2, 7, 0), 0.2)}));
  EXPECT_EQ(e.added_links, (std::vector<Link>{L(0, 17), L(17, 18)}));
  EXPECT_TRUE(e.removed_nodes.empty());
  EXPECT_TRUE(e.removed_links.empty());
  EXPECT_TRUE(e.changed_nodes.empty());  // the destination keeps its values
  EXPECT_EQ(e.next_id, NodeId{19});
  EXPECT_EQ(r->report.nodes, Ids({17, 18}));
  EXPECT_TRUE(ApplyValidateUndo(s, e));
}

// Paper fig. 3: pasted on a joint, the destination becomes a branching node.
TEST(PasteTest, DestinationInheritsTheSourcesCopiedLinks) {
  Skeleton s = MakeHuman();
  PasteParams p;
  p.clipboard = CopyOf(s, Ids({2, 3, 6, 9}), 2);  // the shoulders and three neighbours
  p.destination = NodeId{1};                      // the neck, a joint
  StatusOr<OpResult> r = Paste(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_links, (std::vector<Link>{L(1, 17), L(1, 18), L(1, 19)}));
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Degree(NodeId{1}), 5u);
  EXPECT_EQ(KindOf(after, NodeId{1}), NodeKind::kBranching);
  // Offsets from the source are kept: 3 was at (-1, 0, 0) from 2.
  EXPECT_EQ(after.Get(NodeId{17}).position, Vec3(-1, 6, 0));
  EXPECT_EQ(after.Get(NodeId{19}).position, Vec3(0, 5, 0));
}

TEST(PasteTest, RotatesAboutTheDestination) {
  Skeleton s = MakeHuman();
  PasteParams p;
  p.clipboard = CopyOf(s, Ids({3, 4, 5}), 3);
  p.destination = NodeId{0};
  p.rotation = RotationSpec::AxisAngle(Vec3(0, 0, 1), M_PI / 2);
  StatusOr<OpResult> r = Paste(s, p);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.added_nodes.size(), 2u);
  EXPECT_NEAR((r->edit.added_nodes[0].position - Vec3(0, 6, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((r->edit.added_nodes[1].position - Vec3(0, 5, 0)).norm(), 0, 1e-12);
}

TEST(PasteTest, ClearsFlagsOfNodesThatAreNotJointsAfterwards) {
  Skeleton s = MakeHuman();
  PasteParams p;
  p.clipboard = CopyOf(s, Ids({3, 4}), 3);  // the elbow 4 ends the copy: a leaf
  p.destination = NodeId{7};                // the right elbow, an articulation
  StatusOr<OpResult> r = Paste(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_nodes, std::vector<Node>{MakeNode(17, Vec3(1, 5, 0), 0.25, false)});
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after, MakeNode(7, Vec3(2, 5, 0), 0.25, false));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(PasteTest, WorksAcrossDocuments) {
  Skeleton human = MakeHuman();
  Skeleton chain = MakeChain(3);
  PasteParams p;
  p.clipboard = CopyOf(human, Ids({10, 11, 12, 13, 14, 15, 16}), 10);  // pelvis and legs
  p.destination = NodeId{2};
  StatusOr<OpResult> r = Paste(chain, p);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.added_nodes.size(), 6u);
  EXPECT_EQ(r->edit.added_nodes.front().id, NodeId{3});
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(chain, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 9u);
  EXPECT_EQ(CountComponents(after), 1u);
  EXPECT_EQ(after.Get(NodeId{3}).position, Vec3(1.5, -1, 0));  // 11 was at (-0.5, -1) from 10
}

TEST(PasteTest, OnlyTheSourceMeansNothingToAdd) {
  Skeleton s = MakeChain(3);
  PasteParams p;
  p.clipboard = CopyOf(s, Ids({1}), 1);
  p.destination = NodeId{0};
  StatusOr<OpResult> r = Paste(s, p);
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.empty());
}

TEST(PasteTest, RefusesAnUnknownDestination) {
  Skeleton s = MakeChain(3);
  PasteParams p;
  p.clipboard = CopyOf(s, Ids({0, 1}), 1);
  p.destination = NodeId{12};
  StatusOr<OpResult> r = Paste(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({12}));
}

TEST(PasteTest, RefusesAMalformedClipboardOrRotation) {
  Skeleton s = MakeChain(3);
  PasteParams p;
  p.destination = NodeId{0};
  StatusOr<OpResult> r = Paste(s, p);
  EXPECT_CODE(r, kInvalidArgument);  // empty clipboard
  p.clipboard = CopyOf(s, Ids({0, 1, 2}), 1);
  p.clipboard.links.pop_back();  // 2 no longer connected
  r = Paste(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "MALFORMED_CLIPBOARD");
  p.clipboard = CopyOf(s, Ids({0, 1, 2}), 1);
  p.rotation = RotationSpec::Quaternion(0, 0, 0, 0);
  r = Paste(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "ZERO_QUATERNION");
}

TEST(PasteTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    for (NodeId centre : SpreadIds(s, 4)) {
      std::vector<NodeId> nodes{centre};
      for (NodeId n : s.Neighbors(centre)) nodes.push_back(n);
      Clipboard c = CopyOf(s, nodes, Value(centre));
      for (NodeId destination : SpreadIds(s, 8)) {
        PasteParams p;
        p.clipboard = c;
        p.destination = destination;
        p.rotation = RotationSpec::AxisAngle(Vec3(1, 1, 0), 0.4);
        StatusOr<OpResult> r = Paste(s, p);
        ASSERT_OK(r);
        Skeleton after;
        EXPECT_TRUE(ApplyValidateUndo(s, r->edit, &after))
            << named.name << " centre " << ToString(centre) << " on " << ToString(destination);
        EXPECT_EQ(after.NodeCount(), s.NodeCount() + nodes.size() - 1);
      }
    }
  }
}

}  // namespace
}  // namespace skeletonlab
