#include "skeletonlab/ops/set_radius.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "node_ops_test_util.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using ops::RadiusMode;
using ops::SetRadius;
using ops::SetRadiusParams;

SetRadiusParams Params(std::vector<NodeId> nodes, RadiusMode mode, double value) {
  SetRadiusParams p;
  p.nodes = std::move(nodes);
  p.mode = mode;
  p.value = value;
  return p;
}

double RadiusAfter(const Skeleton& s, const Edit& e, std::uint64_t id) {
  return Applied(s, e).Get(NodeId{id}).radius;
}

TEST(SetRadiusTest, SetScaleAndAddGiveExactRadii) {
  Skeleton s = MakeHuman();  // radii: 0 -> 0.6, 5 -> 0.2, 9 -> 0.7
  StatusOr<OpResult> set = SetRadius(s, Params(Ids({0, 5}), RadiusMode::kSet, 0.45));
  ASSERT_OK(set);
  ASSERT_EQ(set->edit.changed_nodes.size(), 2u);
  EXPECT_EQ(set->edit.changed_nodes[0].after, MakeNode(0, Vec3(0, 7, 0), 0.45));
  EXPECT_EQ(set->edit.changed_nodes[1].after, MakeNode(5, Vec3(-3, 5, 0), 0.45));
  EXPECT_EQ(RadiusAfter(s, set->edit, 9), 0.7);

  StatusOr<OpResult> scale = SetRadius(s, Params(Ids({0, 5}), RadiusMode::kScale, 1.5));
  ASSERT_OK(scale);
  EXPECT_EQ(RadiusAfter(s, scale->edit, 0), 0.6 * 1.5);
  EXPECT_EQ(RadiusAfter(s, scale->edit, 5), 0.2 * 1.5);

  StatusOr<OpResult> add = SetRadius(s, Params(Ids({0, 9}), RadiusMode::kAdd, -0.125));
  ASSERT_OK(add);
  EXPECT_EQ(RadiusAfter(s, add->edit, 0), 0.6 - 0.125);
  EXPECT_EQ(RadiusAfter(s, add->edit, 9), 0.7 - 0.125);
  EXPECT_TRUE(ApplyValidateUndo(s, add->edit));
}

TEST(SetRadiusTest, ZeroIsAllowedAndReportNamesOnlyChangedNodes) {
  Skeleton s = MakeChain(3);
  StatusOr<OpResult> r = SetRadius(s, Params(Ids({0, 1}), RadiusMode::kAdd, -0.25));
  ASSERT_OK(r);
  EXPECT_EQ(RadiusAfter(s, r->edit, 0), 0.0);
  EXPECT_FALSE(std::signbit(RadiusAfter(s, r->edit, 1)));
  StatusOr<OpResult> same = SetRadius(s, Params(Ids({0, 2}), RadiusMode::kScale, 1.0));
  ASSERT_OK(same);
  EXPECT_TRUE(same->edit.empty());
  EXPECT_TRUE(same->report.nodes.empty());
  StatusOr<OpResult> some = SetRadius(s, Params(Ids({0, 1}), RadiusMode::kSet, 0.25));
  ASSERT_OK(some);
  EXPECT_TRUE(some->report.nodes.empty());
  StatusOr<OpResult> neg_zero = SetRadius(s, Params(Ids({0}), RadiusMode::kSet, -0.0));
  ASSERT_OK(neg_zero);
  EXPECT_FALSE(std::signbit(RadiusAfter(s, neg_zero->edit, 0)));
}

TEST(SetRadiusTest, RefusesANegativeResultNamingTheNodes) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = SetRadius(s, Params(Ids({0, 5, 13}), RadiusMode::kAdd, -0.3));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "NEGATIVE_RADIUS");
  EXPECT_EQ(r.status().nodes(), Ids({5, 13}));  // 0.2 and 0.25; node 0 has 0.6
  r = SetRadius(s, Params(Ids({1, 2}), RadiusMode::kSet, -1));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().nodes(), Ids({1, 2}));
  r = SetRadius(s, Params(Ids({1}), RadiusMode::kScale, -2));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "NEGATIVE_SCALE");
}

TEST(SetRadiusTest, RefusesNonFiniteValuesAndResults) {
  Skeleton s = MakeHuman();
  double inf = std::numeric_limits<double>::infinity();
  StatusOr<OpResult> r =
      SetRadius(s, Params(Ids({1}), RadiusMode::kSet, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().nodes(), Ids({1}));
  EXPECT_CODE(SetRadius(s, Params(Ids({1}), RadiusMode::kAdd, inf)), kInvalidArgument);
  r = SetRadius(s, Params(Ids({0, 1}), RadiusMode::kScale, 1e308));  // 0.6e308 ok, 0.4e308 ok
  EXPECT_OK(r);
  r = SetRadius(s, Params(Ids({0, 5}), RadiusMode::kScale, 1.5e308));  // 0.6 * 1.5e308 is finite
  EXPECT_OK(r);
  r = SetRadius(Applied(s, r->edit), Params(Ids({0, 5}), RadiusMode::kScale, 10));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "NON_FINITE");
  EXPECT_EQ(r.status().nodes(), Ids({0, 5}));
}

TEST(SetRadiusTest, RefusesBadNodeLists) {
  Skeleton s = MakeChain(3);
  EXPECT_CODE(SetRadius(s, Params({}, RadiusMode::kSet, 1)), kInvalidArgument);
  EXPECT_CODE(SetRadius(s, Params(Ids({1, 1}), RadiusMode::kSet, 1)), kInvalidArgument);
  StatusOr<OpResult> r = SetRadius(s, Params(Ids({1, 4}), RadiusMode::kSet, 1));
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({4}));
}

// Regression (docs/architecture.md, "The original tool's defects"): radius
// edits were not undoable in the original tool.
TEST(SetRadiusTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : NodeOpsCorpus()) {
    const Skeleton& s = named.skeleton;
    std::vector<NodeId> all = s.SortedIds();
    for (auto [mode, value] : {std::pair{RadiusMode::kSet, 0.125},
                               {RadiusMode::kScale, 1.75},
                               {RadiusMode::kScale, 0.0},
                               {RadiusMode::kAdd, 0.3}}) {
      StatusOr<OpResult> r = SetRadius(s, Params(all, mode, value));
      ASSERT_OK(r);
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name;
    }
  }
}

}  // namespace
}  // namespace skeletonlab
