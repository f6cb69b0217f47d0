#include "skeletonlab/ops/move.h"

#include <gtest/gtest.h>

#include <limits>

#include "node_ops_test_util.h"
#include "testing/fake_surfaces.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::Move;
using ops::MoveParams;

MoveParams Params(std::vector<NodeId> nodes, const Vec3& t, bool keep_inside = false) {
  MoveParams p;
  p.nodes = std::move(nodes);
  p.translation = t;
  p.keep_inside = keep_inside;
  return p;
}

TEST(MoveTest, TranslatesTheGivenNodesOnly) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Move(s, Params(Ids({0, 2}), Vec3(0, 1, -2)), nullptr);
  ASSERT_OK(r);
  const Edit& e = r->edit;
  ASSERT_EQ(e.changed_nodes.size(), 2u);
  EXPECT_EQ(e.changed_nodes[0].before, MakeNode(0, Vec3(0, 0, 0), 0.25));
  EXPECT_EQ(e.changed_nodes[0].after, MakeNode(0, Vec3(0, 1, -2), 0.25));
  EXPECT_EQ(e.changed_nodes[1].after, MakeNode(2, Vec3(2, 1, -2), 0.25));
  EXPECT_TRUE(e.added_nodes.empty());
  EXPECT_TRUE(e.removed_nodes.empty());
  EXPECT_TRUE(e.added_links.empty());
  EXPECT_TRUE(e.removed_links.empty());
  EXPECT_EQ(r->report.nodes, Ids({0, 2}));
  Skeleton after;
  EXPECT_TRUE(ApplyValidateUndo(s, e, &after));
  EXPECT_EQ(after.Get(NodeId{1}).position, Vec3(1, 0, 0));
}

TEST(MoveTest, KeepsRadiiAndArticulations) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = Move(s, Params(Ids({4}), Vec3(0, -0.5, 0)), nullptr);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after, MakeNode(4, Vec3(-2, 4.5, 0), 0.25, true));
}

TEST(MoveTest, RefusesMalformedParameters) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(Move(s, Params({}, Vec3(1, 0, 0)), nullptr), kInvalidArgument);
  StatusOr<OpResult> dup = Move(s, Params(Ids({1, 2, 1}), Vec3(1, 0, 0)), nullptr);
  EXPECT_CODE(dup, kInvalidArgument);
  EXPECT_EQ(dup.status().nodes(), Ids({1}));
  StatusOr<OpResult> nan =
      Move(s, Params(Ids({1}), Vec3(0, std::numeric_limits<double>::quiet_NaN(), 0)), nullptr);
  EXPECT_CODE(nan, kInvalidArgument);
  EXPECT_EQ(nan.status().nodes(), Ids({1}));
}

TEST(MoveTest, RefusesUnknownNodesNamingThem) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = Move(s, Params(Ids({1, 7, 9}), Vec3(1, 0, 0)), nullptr);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({7, 9}));
}

TEST(MoveTest, KeepInsideAllowsAMoveThatStaysInsideTheMesh) {
  Skeleton s = MakeChain(3);  // x = 0, 1, 2
  SphereSurface sphere(Vec3::Zero(), 10);
  StatusOr<OpResult> r = Move(s, Params(Ids({0, 1, 2}), Vec3(7.5, 0, 0), true), &sphere);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.changed_nodes.size(), 3u);
}

TEST(MoveTest, KeepInsideRefusesAMoveThatWouldLeaveTheMesh) {
  Skeleton s = MakeChain(3);
  SphereSurface sphere(Vec3::Zero(), 10);
  // Nodes 1 and 2 would land on x = 9 (inside) and x = 10 (on the surface, not inside).
  StatusOr<OpResult> r = Move(s, Params(Ids({1, 2}), Vec3(8, 0, 0), true), &sphere);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().reason(), "WOULD_LEAVE_MESH");
  EXPECT_EQ(r.status().nodes(), Ids({2}));
  // All of them, when all would be outside.
  r = Move(s, Params(Ids({0, 1, 2}), Vec3(0, 0, 20), true), &sphere);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().nodes(), Ids({0, 1, 2}));
  // The same move without keep inside is fine.
  EXPECT_OK(Move(s, Params(Ids({0, 1, 2}), Vec3(0, 0, 20)), &sphere));
}

TEST(MoveTest, KeepInsideWorksWithACappedCylinder) {
  Skeleton s = MakeChain(3);
  CylinderSurface tube(Vec3(-1, 0, 0), Vec3(3, 0, 0), 0.5);
  EXPECT_OK(Move(s, Params(Ids({0, 1, 2}), Vec3(0, 0.4, 0), true), &tube));
  StatusOr<OpResult> r = Move(s, Params(Ids({0, 1, 2}), Vec3(1.2, 0, 0), true), &tube);
  EXPECT_CODE(r, kFailedPrecondition);
  EXPECT_EQ(r.status().nodes(), Ids({2}));  // x = 2.2 is inside, 3.2 beyond the cap
  r = Move(s, Params(Ids({1}), Vec3(0, 0, 0.6), true), &tube);
  EXPECT_EQ(r.status().nodes(), Ids({1}));
}

TEST(MoveTest, KeepInsideNeedsAClosedMesh) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> none = Move(s, Params(Ids({1}), Vec3(0.1, 0, 0), true), nullptr);
  EXPECT_CODE(none, kFailedPrecondition);
  EXPECT_EQ(none.status().reason(), "NO_MESH");
  EXPECT_EQ(none.status().nodes(), Ids({1}));
  CylinderSurface open_tube(Vec3(-1, 0, 0), Vec3(3, 0, 0), 0.5, /*capped=*/false);
  StatusOr<OpResult> open = Move(s, Params(Ids({1}), Vec3(0.1, 0, 0), true), &open_tube);
  EXPECT_CODE(open, kFailedPrecondition);
  EXPECT_EQ(open.status().reason(), "MESH_NOT_CLOSED");
  // Without keep inside the mesh is not consulted at all.
  EXPECT_OK(Move(s, Params(Ids({1}), Vec3(0.1, 0, 0)), &open_tube));
}

TEST(MoveTest, EditOfAOneNodeMoveDoesNotGrowWithTheSkeleton) {
  Skeleton big = MakeChain(200000);
  StatusOr<OpResult> r = Move(big, Params(Ids({100000}), Vec3(0, 1, 0)), nullptr);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(100000, 1, 0));
}

// Regression (docs/architecture.md, "The original tool's defects"): moves were
// not undoable in the original tool.
TEST(MoveTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::vector<NodeId> all = s.SortedIds();
    StatusOr<OpResult> r = Move(s, Params(all, Vec3(0.3, -1.7, 2.1)), nullptr);
    ASSERT_OK(r);
    EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name;
    for (NodeId id : all) {
      StatusOr<OpResult> one = Move(s, Params({id}, Vec3(-0.1, 0.2, 1e-3)), nullptr);
      ASSERT_OK(one);
      EXPECT_TRUE(ApplyValidateUndo(s, one->edit)) << named.name << " node " << ToString(id);
    }
  }
}

}  // namespace
}  // namespace skeletonlab
