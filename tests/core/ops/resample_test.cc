#include "skeletonlab/ops/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "branch_ops_test_util.h"
#include "skeletonlab/algo/polyline.h"
#include "skeletonlab/graph/topology.h"
#include "testing/test_skeletons.h"
#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using namespace skeletonlab::testing;
using namespace skeletonlab::testing::branchops;
using ops::Resample;
using ops::ResampleCurve;
using ops::ResampleMode;
using ops::ResampleParams;

ResampleParams Count(std::int64_t count, std::vector<Link> branches = {}) {
  ResampleParams p;
  p.branches = std::move(branches);
  p.mode = ResampleMode::kCount;
  p.count = count;
  return p;
}

TEST(ResampleTest, SubsamplingReusesInteriorIdsInOrder) {
  Skeleton s = MakeChain(5);  // 0..4 along x, spacing 1
  StatusOr<OpResult> r = Resample(s, Count(3));
  ASSERT_OK(r);
  const Edit& e = r->edit;
  ASSERT_EQ(e.changed_nodes.size(), 1u);
  EXPECT_EQ(e.changed_nodes[0].after.id, N(1));
  EXPECT_EQ(e.changed_nodes[0].after.position, Vec3(2, 0, 0));
  EXPECT_EQ(e.changed_nodes[0].after.radius, 0.25);
  ASSERT_EQ(e.removed_nodes.size(), 2u);
  EXPECT_EQ(e.removed_nodes[0].id, N(2));
  EXPECT_EQ(e.removed_nodes[1].id, N(3));
  EXPECT_EQ(e.added_links, std::vector<Link>{Ln(1, 4)});
  EXPECT_TRUE(e.added_nodes.empty());
  EXPECT_TRUE(ApplyValidateUndo(s, e));
  EXPECT_EQ(r->report.values[1], (std::pair<std::string, double>{"nodes_before", 5}));
  EXPECT_EQ(r->report.values[2], (std::pair<std::string, double>{"nodes_after", 3}));
}

TEST(ResampleTest, SupersamplingAddsNodesWithInterpolatedRadii) {
  Skeleton s = Build({{0, 0, 0, 0, 1}, {1, 1, 0, 0, 1}, {2, 2, 0, 0, 3}}, {{0, 1}, {1, 2}});
  StatusOr<OpResult> r = Resample(s, Count(5));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(r->edit.next_id, N(5));
  std::vector<NodeId> chain = ChainFrom(after, N(0));
  EXPECT_EQ(chain, Ids({0, 1, 3, 4, 2}));
  std::vector<Vec3> pos = PositionsOf(after, chain);
  std::vector<double> rad = RadiiOf(after, chain);
  const double xs[] = {0, 0.5, 1, 1.5, 2};
  const double rs[] = {1, 1, 1, 2, 3};
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(Near(pos[i], Vec3(xs[i], 0, 0), 1e-12)) << i;
    EXPECT_NEAR(rad[i], rs[i], 1e-12) << i;
  }
}

TEST(ResampleTest, ArticulationsKeepTheirPlaceAndTheCountIsShared) {
  Skeleton s = MakeHuman();  // left arm 2 (0,5) - 3 (-1,5) - 4* (-2,5) - 5 (-3,5)
  StatusOr<OpResult> r = Resample(s, Count(6, {Ln(4, 5)}));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  // Three new interior nodes over stretches of length 2 (2..4) and 1 (4..5):
  // two in the first, one in the second (spacing 2/3 and 1/2).
  std::vector<NodeId> chain = ChainFrom(after, N(5));
  ASSERT_EQ(chain.size(), 6u);
  EXPECT_EQ(chain, Ids({5, 18, 4, 17, 3, 2}));
  std::vector<Vec3> pos = PositionsOf(after, chain);
  std::vector<double> rad = RadiiOf(after, chain);
  EXPECT_EQ(pos[0], Vec3(-3, 5, 0));
  EXPECT_TRUE(Near(pos[1], Vec3(-2.5, 5, 0), 1e-12));
  EXPECT_EQ(pos[2], Vec3(-2, 5, 0));
  EXPECT_TRUE(Near(pos[3], Vec3(-4.0 / 3, 5, 0), 1e-12));
  EXPECT_TRUE(Near(pos[4], Vec3(-2.0 / 3, 5, 0), 1e-12));
  EXPECT_NEAR(rad[1], 0.225, 1e-12);
  EXPECT_NEAR(rad[3], 0.3 + (0.25 - 0.3) / 3, 1e-12);
  EXPECT_NEAR(rad[4], 0.8 + (0.3 - 0.8) * 2 / 3, 1e-12);
  EXPECT_TRUE(after.Get(N(4)).articulation);
  EXPECT_EQ(after.Get(N(4)).radius, 0.25);
}

TEST(ResampleTest, RefusesACountBelowTheMinimumNamingTheFixedNodes) {
  Skeleton s = MakeHuman();
  StatusOr<OpResult> r = Resample(s, Count(2, {Ln(4, 5)}));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "BAD_COUNT");
  EXPECT_EQ(r.status().nodes(), Ids({2, 4, 5}));
  EXPECT_OK(Resample(s, Count(3, {Ln(4, 5)})));
}

TEST(ResampleTest, RingsAreAnchoredAtTheirFirstNode) {
  Skeleton s = MakeRing(8);
  StatusOr<OpResult> r = Resample(s, Count(4));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 4u);
  EXPECT_EQ(CountBranches(after).ring, 1u);
  EXPECT_EQ(after.Get(N(0)).position, s.Get(N(0)).position);
  // The other three lie on the original ring polyline, a quarter of it apart.
  std::vector<algo::Point> ring;
  for (int i = 0; i <= 8; ++i) ring.push_back(s.Get(N(i % 8)).position);
  after.ForEachNode([&](const Node& n) {
    EXPECT_LT(algo::DistanceToPolyline(n.position, ring), 1e-9) << ToString(n.id);
  });
  // Fewer than 3 nodes cannot make a ring.
  StatusOr<OpResult> bad = Resample(s, Count(2));
  EXPECT_CODE(bad, kInvalidArgument);
  EXPECT_EQ(bad.status().nodes(), Ids({0}));
}

TEST(ResampleTest, RingsWithArticulationsKeepThem) {
  Skeleton s = MakeRing(8);
  Node n3 = s.Get(N(3));
  n3.articulation = true;
  s.SetNode(n3);
  Node n6 = s.Get(N(6));
  n6.articulation = true;
  s.SetNode(n6);
  // Two fixed nodes on a cycle need one node between them on one side.
  EXPECT_CODE(Resample(s, Count(2)), kInvalidArgument);
  StatusOr<OpResult> r = Resample(s, Count(3));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 3u);
  EXPECT_TRUE(after.Contains(N(3)));
  EXPECT_TRUE(after.Contains(N(6)));
  EXPECT_TRUE(after.Get(N(3)).articulation);
}

TEST(ResampleTest, LoopingBranchesKeepAtLeastThreeNodes) {
  Skeleton s = MakeLasso();  // loop 0-1-2-3-0
  StatusOr<OpResult> bad = Resample(s, Count(2, {Ln(1, 2)}));
  EXPECT_CODE(bad, kInvalidArgument);
  EXPECT_EQ(bad.status().nodes(), Ids({0}));
  StatusOr<OpResult> r = Resample(s, Count(3, {Ln(1, 2)}));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 5u);
  EXPECT_EQ(CountLoops(after), 1u);
  StatusOr<OpResult> more = Resample(s, Count(9, {Ln(1, 2)}));
  ASSERT_OK(more);
  EXPECT_TRUE(ApplyValidateUndo(s, more->edit, &after));
  EXPECT_EQ(after.NodeCount(), 11u);
}

TEST(ResampleTest, AnInternalBranchNeverDuplicatesALinkBetweenItsEnds) {
  // 0 and 1 are linked directly and also by 0-2-1 and 0-3-4-1.
  Skeleton s = Build({{0, 0, 0, 0, 0.3},
                      {1, 4, 0, 0, 0.3},
                      {2, 2, 1, 0, 0.2},
                      {3, 1, -1, 0, 0.2},
                      {4, 3, -1, 0, 0.2}},
                     {{0, 1}, {0, 2}, {2, 1}, {0, 3}, {3, 4}, {4, 1}});
  StatusOr<OpResult> bad = Resample(s, Count(2, {Ln(3, 4)}));
  EXPECT_CODE(bad, kInvalidArgument);
  EXPECT_EQ(bad.status().nodes(), Ids({0, 1}));
  StatusOr<OpResult> r = Resample(s, Count(3, {Ln(3, 4)}));
  ASSERT_OK(r);
  EXPECT_TRUE(ApplyValidateUndo(s, r->edit));
  // All branches at once: 0-2-1 and 0-3-4-1 both keep an interior node.
  StatusOr<OpResult> all = Resample(s, Count(3));
  ASSERT_OK(all);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, all->edit, &after));
  EXPECT_EQ(after.LinkCount(), 6u);  // the direct link 0-1 got a node too
}

TEST(ResampleTest, SpacingMode) {
  Skeleton s = MakeChain(5);  // length 4
  ResampleParams p;
  p.mode = ResampleMode::kSpacing;
  p.spacing = 2;
  StatusOr<OpResult> r = Resample(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 3u);
  p.spacing = 0.5;
  r = Resample(s, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  ASSERT_EQ(after.NodeCount(), 9u);
  std::vector<Vec3> pos = PositionsOf(after, ChainFrom(after, N(0)));
  for (int i = 0; i < 9; ++i) EXPECT_TRUE(Near(pos[i], Vec3(0.5 * i, 0, 0), 1e-12)) << i;
  p.spacing = 100;  // never below the minimum
  r = Resample(s, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 2u);
}

TEST(ResampleTest, PercentageMode) {
  Skeleton s = MakeChain(9);
  ResampleParams p;
  p.mode = ResampleMode::kPercentage;
  p.percentage = 50;  // 4.5 rounds to 5
  StatusOr<OpResult> r = Resample(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 5u);
  p.percentage = 1;  // raised to the minimum
  r = Resample(s, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 2u);
  p.percentage = 300;
  r = Resample(s, p);
  ASSERT_OK(r);
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 27u);
}

// A zigzag branch between two branching stars (so it is internal).
Skeleton Zigzag() {
  std::vector<NodeSpec> nodes;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> links;
  for (int i = 0; i < 10; ++i) {
    nodes.push_back({std::uint64_t(i), double(i), (i % 2) * 1.5, 0.3 * i, 0.2 + 0.05 * i});
    if (i > 0) links.emplace_back(i - 1, i);
  }
  nodes.push_back({10, -1, 1, 0, 0.1});
  nodes.push_back({11, -1, -1, 0, 0.1});
  nodes.push_back({12, 10, 1, 3, 0.1});
  nodes.push_back({13, 10, -1, 3, 0.1});
  links.insert(links.end(), {{0, 10}, {0, 11}, {9, 12}, {9, 13}});
  return Build(nodes, links);
}

TEST(ResampleTest, SuperSamplingKeepsThePolylineShapeExactly) {
  Skeleton s = Zigzag();
  std::vector<algo::Point> original;
  for (int i = 0; i < 10; ++i) original.push_back(s.Get(N(i)).position);
  StatusOr<OpResult> r = Resample(s, Count(400, {Ln(4, 5)}));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  EXPECT_EQ(after.NodeCount(), 400u + 4u);
  // Every node of the new branch lies on the original polyline...
  // Node 1 is the first interior node again (ids are reused in order).
  StatusOr<Branch> br = BranchOf(after, N(0), N(1));
  ASSERT_OK(br);
  ASSERT_EQ(br->nodes.size(), 400u);
  std::vector<algo::Point> resampled;
  for (NodeId id : br->nodes) {
    resampled.push_back(after.Get(id).position);
    EXPECT_LT(algo::DistanceToPolyline(after.Get(id).position, original), 1e-9);
  }
  // ...and the new polyline passes near every original corner (at most half
  // the new spacing away, along the corner's bisector).
  double spacing = algo::PolylineLength(original) / 399;
  for (const algo::Point& q : original) EXPECT_LT(algo::DistanceToPolyline(q, resampled), spacing);
}

TEST(ResampleTest, SmoothCurveSuperSamplingPassesThroughTheOriginalNodes) {
  Skeleton s = Zigzag();
  std::vector<algo::Point> original;
  for (int i = 0; i < 10; ++i) original.push_back(s.Get(N(i)).position);
  ResampleParams p = Count(2000, {Ln(4, 5)});
  p.curve = ResampleCurve::kCatmullRom;
  StatusOr<OpResult> r = Resample(s, p);
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
  StatusOr<Branch> br = BranchOf(after, N(0), N(1));
  ASSERT_OK(br);
  ASSERT_EQ(br->nodes.size(), 2000u);
  std::vector<algo::Point> resampled;
  for (NodeId id : br->nodes) resampled.push_back(after.Get(id).position);
  const double length = algo::PolylineLength(original);
  for (std::size_t i = 0; i < original.size(); ++i)
    EXPECT_LT(algo::DistanceToPolyline(original[i], resampled), 1e-4 * length) << "node " << i;
  // The curve is smooth: it leaves the original polyline between the corners.
  double off = 0;
  for (const algo::Point& q : resampled) off = std::max(off, algo::DistanceToPolyline(q, original));
  EXPECT_GT(off, 0.05);
}

TEST(ResampleTest, RefusesMalformedParameters) {
  Skeleton s = MakeChain(5);
  StatusOr<OpResult> r = Resample(s, Count(0));
  EXPECT_CODE(r, kInvalidArgument);
  EXPECT_EQ(r.status().reason(), "BAD_COUNT");
  EXPECT_CODE(Resample(s, Count(-3)), kInvalidArgument);
  ResampleParams p;
  p.mode = ResampleMode::kSpacing;
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    p.spacing = bad;
    r = Resample(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_SPACING");
  }
  p.mode = ResampleMode::kPercentage;
  for (double bad : {0.0, -10.0, std::numeric_limits<double>::quiet_NaN()}) {
    p.percentage = bad;
    r = Resample(s, p);
    EXPECT_CODE(r, kInvalidArgument);
    EXPECT_EQ(r.status().reason(), "BAD_PERCENTAGE");
  }
  r = Resample(s, Count(3, {Ln(1, 3)}));
  EXPECT_CODE(r, kNotFound);
  EXPECT_EQ(r.status().nodes(), Ids({1, 3}));
}

TEST(ResampleTest, RefusesOversizedResults) {
  Skeleton s = MakeChain(5);
  StatusOr<OpResult> r = Resample(s, Count(ops::kMaxResampleNodes + 1));
  EXPECT_CODE(r, kResourceExhausted);
  EXPECT_EQ(r.status().reason(), "TOO_MANY_NODES");
  ResampleParams p;
  p.mode = ResampleMode::kSpacing;
  p.spacing = 1e-300;
  EXPECT_CODE(Resample(s, p), kResourceExhausted);
  p.mode = ResampleMode::kPercentage;
  p.percentage = 1e300;
  EXPECT_CODE(Resample(s, p), kResourceExhausted);
}

// Regression (docs/architecture.md, "The original tool's defects"): branches
// were built only from branching nodes, so a plain chain, a ring and the
// stretch between an articulation and a leaf had no branch.
TEST(ResampleTest, ChainsRingsAndArticulationToLeafStretchesAreBranches) {
  ResampleParams p;
  p.mode = ResampleMode::kPercentage;
  p.percentage = 200;
  for (Skeleton s : {MakeChain(7), MakeRing(8)}) {
    StatusOr<OpResult> r = Resample(s, p);
    ASSERT_OK(r);
    Skeleton after;
    ASSERT_TRUE(ApplyValidateUndo(s, r->edit, &after));
    EXPECT_GT(after.NodeCount(), s.NodeCount());
  }
  // The human's right arm 2-6-7*-8: the stretch from the elbow 7 to the hand 8
  // gets a node too.
  Skeleton human = MakeHuman();
  StatusOr<OpResult> r = Resample(human, Count(6, {Ln(7, 8)}));
  ASSERT_OK(r);
  Skeleton after;
  ASSERT_TRUE(ApplyValidateUndo(human, r->edit, &after));
  EXPECT_EQ(after.Degree(N(8)), 1u);
  EXPECT_FALSE(after.HasLink(N(7), N(8)));
}

TEST(ResampleTest, ApplyValidateUndoOnEveryTestSkeleton) {
  for (const NamedSkeleton& named : Corpus()) {
    const Skeleton& s = named.skeleton;
    std::vector<ResampleParams> variants;
    variants.push_back(Count(5));
    ResampleParams half;
    half.mode = ResampleMode::kPercentage;
    half.percentage = 50;
    variants.push_back(half);
    ResampleParams twice = half;
    twice.percentage = 200;
    twice.curve = ResampleCurve::kCatmullRom;
    variants.push_back(twice);
    ResampleParams spaced;
    spaced.mode = ResampleMode::kSpacing;
    spaced.spacing = std::max(MeanRadius(s), 1e-3);
    variants.push_back(spaced);
    for (const ResampleParams& p : variants) {
      StatusOr<OpResult> r = Resample(s, p);
      ASSERT_OK(r);
      EXPECT_TRUE(ApplyValidateUndo(s, r->edit)) << named.name << " mode " << int(p.mode);
    }
  }
}

}  // namespace
}  // namespace skeletonlab
