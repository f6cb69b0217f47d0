#include "skeletonlab/ops/transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "node_ops_test_util.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::RotationSpec;
using ops::Transform;
using ops::TransformParams;

void ExpectNear(const Vec3& got, const Vec3& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, 1e-12) << got.transpose() << " vs " << want.transpose();
}

Vec3 PositionAfter(const Skeleton& s, const Edit& e, std::uint64_t id) {
  return Applied(s, e).Get(NodeId{id}).position;
}

TEST(TransformTest, RotatesAboutTheCentroidByDefault) {
  Skeleton s = MakeChain(3);  // x = 0, 1, 2: centroid (1, 0, 0)
  TransformParams p;
  p.nodes = Ids({0, 1, 2});
  p.rotation = RotationSpec::AxisAngle(Vec3(0, 0, 1), M_PI / 2);
  StatusOr<OpResult> r = Transform(s, p);
  ASSERT_OK(r);
  ExpectNear(PositionAfter(s, r->edit, 0), Vec3(1, -1, 0));
  ExpectNear(PositionAfter(s, r->edit, 1), Vec3(1, 0, 0));
  ExpectNear(PositionAfter(s, r->edit, 2), Vec3(1, 1, 0));
  EXPECT_TRUE(r->edit.added_links.empty());
  EXPECT_TRUE(r->edit.removed_links.empty());
  EXPECT_EQ(r->report.values[0], (std::pair<std::string, double>("pivot_x", 1.0)));
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
}

TEST(TransformTest, QuaternionGivesTheSameMotionAsAxisAngle) {
  Skeleton s = MakeStar(3, 2);
  TransformParams a;
  a.nodes = Ids({1, 2, 3});
  a.rotation = RotationSpec::AxisAngle(Vec3(1, 2, 3), 0.7);
  TransformParams q = a;
  Vec3 axis = Vec3(1, 2, 3).normalized();
  q.rotation =
      RotationSpec::Quaternion(2 * std::cos(0.35), 2 * std::sin(0.35) * axis.x(),
                               2 * std::sin(0.35) * axis.y(), 2 * std::sin(0.35) * axis.z());
  StatusOr<OpResult> ra = Transform(s, a), rq = Transform(s, q);
  ASSERT_OK(ra);
  ASSERT_OK(rq);
  for (std::uint64_t id : {1, 2, 3})
    ExpectNear(PositionAfter(s, ra->edit, id), PositionAfter(s, rq->edit, id));
}

TEST(TransformTest, UsesTheGivenPivotAndTranslationAndKeepsRadiiAndFlags) {
  Skeleton s = MakeHuman();
  TransformParams p;
  p.nodes = Ids({3, 4, 5});  // the left arm, elbow 4 an articulation
  p.rotation = RotationSpec::AxisAngle(Vec3(0, 0, 1), M_PI);
  p.pivot = Vec3(0, 5, 0);
  p.translation = Vec3(0, 0, 1);
  StatusOr<OpResult> r = Transform(s, p);
  ASSERT_OK(r);
  Skeleton after = Applied(s, r->edit);
  ExpectNear(after.Get(NodeId{3}).position, Vec3(1, 5, 1));
  ExpectNear(after.Get(NodeId{4}).position, Vec3(2, 5, 1));
  ExpectNear(after.Get(NodeId{5}).position, Vec3(3, 5, 1));
  EXPECT_EQ(after.Get(NodeId{4}).radius, 0.25);
  EXPECT_TRUE(after.Get(NodeId{4}).articulation);
  EXPECT_EQ(after.Get(NodeId{2}), s.Get(NodeId{2}));
  EXPECT_EQ(r->report.nodes, Ids({3, 4, 5}));
}

TEST(TransformTest, TranslationAloneIsAMove) {
  Skeleton s = MakeChain(2);
  TransformParams p;
  p.nodes = Ids({1});
  p.translation = Vec3(0, 2, 0);
  StatusOr<OpResult> r = Transform(s, p);
  ASSERT_OK(r);
  ASSERT_EQ(r->edit.changed_nodes.size(), 1u);
  EXPECT_EQ(r->edit.changed_nodes[0].after.position, Vec3(1, 2, 0));
}

TEST(TransformTest, RefusesMalformedParametersNamingTheNodes) {
  Skeleton s = MakeChain(3);
  double nan = std::numeric_limits<double>::quiet_NaN();
  TransformParams p;
  EXPECT_CODE(Transform(s, p), kInvalidArgument);  // no nodes
  p.nodes = Ids({0, 1});
  p.rotation = RotationSpec::Quaternion(0, 0, 0, 0);
  StatusOr<OpResult> r = Transform(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "ZERO_QUATERNION");
  EXPECT_EQ(r.status().nodes(), Ids({0, 1}));
  p.rotation = RotationSpec::Identity();
  p.pivot = Vec3(nan, 0, 0);
  EXPECT_CODE(Transform(s, p), kInvalidArgument);
  p.pivot.reset();
  p.translation = Vec3(0, 0, std::numeric_limits<double>::infinity());
  EXPECT_CODE(Transform(s, p), kInvalidArgument);
  p.translation = Vec3::Zero();
  p.nodes = Ids({0, 5});
  r = Transform(s, p);
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({5}));
}

// Regression (docs/architecture.md, "The original tool's defects"): rotations
// were not undoable in the original tool.
TEST(TransformTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    TransformParams p;
    p.nodes = s.SortedIds();
    p.rotation = RotationSpec::AxisAngle(Vec3(0.3, -1, 0.2), 1.234);
    p.translation = Vec3(0.5, 0, -0.25);
    StatusOr<OpResult> r = Transform(s, p);
    ASSERT_OK(r);
    EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name;
    p.nodes = SpreadIds(s, 5);
    p.rotation = RotationSpec::Quaternion(0.9, 0.1, -0.3, 0.2);
    p.pivot = Vec3(1, 2, 3);
    r = Transform(s, p);
    ASSERT_OK(r);
    EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name;
  }
}

}  // namespace
}  // namespace skeletonlab
