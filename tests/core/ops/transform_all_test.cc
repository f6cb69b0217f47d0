#include "skeletonlab/ops/transform_all.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "branch_ops_test_util.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::RotationSpec;
using ops::TransformAll;
using ops::TransformAllParams;

TEST(TransformAllTest, TranslatesEveryNode) {
  Skeleton s = MakeHuman();
  TransformAllParams p;
  p.translation = Vec3(1, -2, 0.5);
  StatusOr<OpResult> r = TransformAll(s, p);
  ASSERT_OK(r);
  EXPECT_EQ(r->edit.changed_nodes.size(), s.NodeCount());
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  s.ForEachNode([&](const Node& n) {
    EXPECT_EQ(after.Get(n.id).position, n.position + Vec3(1, -2, 0.5));
    EXPECT_EQ(after.Get(n.id).radius, n.radius);
    EXPECT_EQ(after.Get(n.id).articulation, n.articulation);
  });
}

TEST(TransformAllTest, RotatesAboutTheCentroidByDefault) {
  Skeleton s = MakeChain(3);  // centroid (1, 0, 0)
  TransformAllParams p;
  p.rotation = RotationSpec::AxisAngle(Vec3::UnitZ(), M_PI / 2);
  StatusOr<OpResult> r = TransformAll(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_TRUE(Near(after.Get(N(0)).position, Vec3(1, -1, 0), 1e-12));
  EXPECT_TRUE(Near(after.Get(N(1)).position, Vec3(1, 0, 0), 1e-12));
  EXPECT_TRUE(Near(after.Get(N(2)).position, Vec3(1, 1, 0), 1e-12));
  EXPECT_EQ(r->report.values[1], (std::pair<std::string, double>{"pivot_x", 1}));
}

TEST(TransformAllTest, ScalesPositionsAndRadiiAboutThePivot) {
  Skeleton s = MakeChain(3);
  TransformAllParams p;
  p.scale = 2;
  p.pivot = Vec3(0, 0, 0);
  StatusOr<OpResult> r = TransformAll(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.Get(N(2)).position, Vec3(4, 0, 0));
  EXPECT_EQ(after.Get(N(2)).radius, 0.5);
  EXPECT_EQ(r->edit.changed_nodes.size(), 3u);  // 0 keeps its place but its radius grows
}

TEST(TransformAllTest, ComposesScaleRotationAndTranslation) {
  Skeleton s = MakeRandomTree(60, 5);
  TransformAllParams p;
  p.rotation = RotationSpec::Quaternion(0.9, 0.1, -0.3, 0.2);
  p.translation = Vec3(3, 4, 5);
  p.scale = 0.5;
  p.pivot = Vec3(1, 1, 1);
  StatusOr<OpResult> r = TransformAll(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  Eigen::Quaterniond q(0.9, 0.1, -0.3, 0.2);
  q.normalize();
  s.ForEachNode([&](const Node& n) {
    Vec3 expected = Vec3(1, 1, 1) + 0.5 * (q * (n.position - Vec3(1, 1, 1))) + Vec3(3, 4, 5);
    EXPECT_TRUE(Near(after.Get(n.id).position, expected, 1e-12));
    EXPECT_DOUBLE_EQ(after.Get(n.id).radius, 0.5 * n.radius);
  });
  // Distances scale uniformly.
  const Node& a = s.Get(N(3));
  const Node& b = s.Get(N(40));
  EXPECT_NEAR((after.Get(N(3)).position - after.Get(N(40)).position).norm(),
              0.5 * (a.position - b.position).norm(), 1e-12);
}

TEST(TransformAllTest, EmptySkeleton) {
  StatusOr<OpResult> r = TransformAll(Skeleton(), {});
  ASSERT_OK(r);
  EXPECT_TRUE(r->edit.empty());
}

TEST(TransformAllTest, RefusesMalformedParameters) {
  Skeleton s = MakeChain(3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf}) {
    TransformAllParams p;
    p.scale = bad;
    StatusOr<OpResult> r = TransformAll(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_SCALE");
  }
  TransformAllParams p;
  p.translation = Vec3(0, nan, 0);
  EXPECT_CODE(TransformAll(s, p), kInvalidArgument);
  p = {};
  p.pivot = Vec3(inf, 0, 0);
  EXPECT_CODE(TransformAll(s, p), kInvalidArgument);
  p = {};
  p.rotation = RotationSpec::AxisAngle(Vec3::Zero(), 1);
  StatusOr<OpResult> r = TransformAll(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "ZERO_AXIS");
}

TEST(TransformAllTest, RefusesResultsBeyondFiniteRange) {
  Skeleton s = Build({{0, 0, 0, 0, 1}, {1, 1e300, 0, 0, 1}, {2, 0, 1, 0, 1}}, {{0, 1}, {0, 2}});
  TransformAllParams p;
  p.scale = 1e10;
  p.pivot = Vec3(0, 0, 0);
  StatusOr<OpResult> r = TransformAll(s, p);
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "NON_FINITE_RESULT");
  EXPECT_EQ(r.status().nodes(), Ids({1}));
}

TEST(TransformAllTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : Corpus()) {
    TransformAllParams p;
    p.rotation = RotationSpec::AxisAngle(Vec3(0, 1, 1), 1.1);
    p.translation = Vec3(-1, 0, 2);
    p.scale = 1.7;
    StatusOr<OpResult> r = TransformAll(named.skeleton, p);
    ASSERT_OK(r);
    EXPECT_TRUE(r->edit.added_links.empty() && r->edit.removed_links.empty());
    EXPECT_TRUE(ApplyValidateUndo(named.skeleton, r->edit)) << named.name;
  }
}

}  // namespace
}  // namespace skeletonlab
