#include "skeletonlab/algo/simplify.h"

#include <gtest/gtest.h>

#include <random>

namespace skeletonlab::algo {
namespace {

using Indices = std::vector<std::size_t>;

// Collinear points; with n - 1 a power of two every distance to the chord is
// exactly 0 in floating point.
std::vector<Point> Line(int n) {
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(0.5 * i, 0.25 * i, -i);
  return pts;
}

// Regression (docs/architecture.md, "The original tool's defects"):
// Douglas-Peucker crashed on a straight branch.
TEST(DouglasPeuckerTest, StraightPolylineKeepsOnlyItsEnds) {
  EXPECT_EQ(DouglasPeucker(Line(9), 0.0), (Indices{0, 8}));
  EXPECT_EQ(DouglasPeucker(Line(10), 1e-9), (Indices{0, 9}));
  EXPECT_EQ(DouglasPeucker(Line(1000), 1e-9), (Indices{0, 999}));
  EXPECT_EQ(DouglasPeucker(Line(2), 0.0), (Indices{0, 1}));
  EXPECT_EQ(DouglasPeucker(Line(1), 0.0), (Indices{0}));
  EXPECT_TRUE(DouglasPeucker(std::vector<Point>{}, 0.0).empty());
}

TEST(DouglasPeuckerTest, MinimumInteriorPicksTheMiddleOnTies) {
  EXPECT_EQ(DouglasPeucker(Line(9), 1.0, 1), (Indices{0, 4, 8}));
  EXPECT_EQ(DouglasPeucker(Line(5), 1.0, 1), (Indices{0, 2, 4}));
  // More than there are: all of them.
  EXPECT_EQ(DouglasPeucker(Line(4), 1.0, 7), (Indices{0, 1, 2, 3}));
}

TEST(DouglasPeuckerTest, KeepsThePeak) {
  std::vector<Point> v = {Point(0, 0, 0), Point(1, 1, 0), Point(2, 2, 0), Point(3, 1, 0),
                          Point(4, 0, 0)};
  EXPECT_EQ(DouglasPeucker(v, 0.5), (Indices{0, 2, 4}));
  EXPECT_EQ(DouglasPeucker(v, 1.99), (Indices{0, 2, 4}));
  EXPECT_EQ(DouglasPeucker(v, 2.0), (Indices{0, 4}));  // deviation must exceed the tolerance
}

TEST(DouglasPeuckerTest, Recursion) {
  // A peak at 3, a corner at 2 and a small bump at 1.
  std::vector<Point> v = {Point(0, 0, 0), Point(1, 0.3, 0), Point(2, 0, 0), Point(3, 4, 0),
                          Point(4, 0, 0)};
  // Against the chord 0-3, point 1 deviates by 0.62 and point 2 by 1.6; then
  // against the chord 0-2, point 1 by 0.3.
  EXPECT_EQ(DouglasPeucker(v, 2.0), (Indices{0, 3, 4}));
  EXPECT_EQ(DouglasPeucker(v, 1.0), (Indices{0, 2, 3, 4}));
  EXPECT_EQ(DouglasPeucker(v, 0.29), (Indices{0, 1, 2, 3, 4}));
  EXPECT_EQ(DouglasPeucker(v, 0.1), (Indices{0, 1, 2, 3, 4}));
}

TEST(DouglasPeuckerTest, ClosedPolylineSplitsAtTheFarthestPoint) {
  std::vector<Point> sq = {Point(0, 0, 0), Point(1, 0, 0), Point(1, 1, 0), Point(0, 1, 0),
                           Point(0, 0, 0)};
  EXPECT_EQ(DouglasPeucker(sq, 1.0), (Indices{0, 2, 4}));
  EXPECT_EQ(DouglasPeucker(sq, 0.1), (Indices{0, 1, 2, 3, 4}));
  EXPECT_EQ(DouglasPeucker(sq, 10.0), (Indices{0, 4}));
  Indices two = DouglasPeucker(sq, 10.0, 2);
  ASSERT_EQ(two.size(), 4u);
  EXPECT_EQ(two[1], 1u);  // ties between 1 and 3 go to the lower index
  EXPECT_EQ(two[2], 2u);
}

TEST(DouglasPeuckerTest, EveryDroppedPointIsWithinTolerance) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.2);
  std::vector<Point> pts;
  for (int i = 0; i < 300; ++i)
    pts.emplace_back(0.1 * i, std::sin(0.05 * i) + noise(rng), noise(rng));
  const double tol = 0.3;
  Indices kept = DouglasPeucker(pts, tol);
  ASSERT_GE(kept.size(), 2u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), 299u);
  EXPECT_LT(kept.size(), 300u);
  for (std::size_t k = 0; k + 1 < kept.size(); ++k)
    for (std::size_t i = kept[k] + 1; i < kept[k + 1]; ++i)
      EXPECT_LE(PointSegmentDistance(pts[i], pts[kept[k]], pts[kept[k + 1]]), tol);
}

TEST(RadiusDistanceTest, DropsNodesInsideTheLastKeptBall) {
  std::vector<Point> pts = {Point(0, 0, 0),   Point(0.3, 0, 0), Point(0.6, 0, 0),
                            Point(1.0, 0, 0), Point(2.0, 0, 0), Point(3.0, 0, 0)};
  std::vector<double> r(pts.size(), 0.25);
  // Threshold scale x 0.5: 0.3 dropped (to 0), 0.6 kept, 1.0 dropped (0.4 to
  // 0.6), 2.0 kept, the end always kept.
  EXPECT_EQ(RadiusDistance(pts, r, 1.0), (Indices{0, 2, 4, 5}));
  EXPECT_EQ(RadiusDistance(pts, r, 0.0), (Indices{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(RadiusDistance(pts, r, 100.0), (Indices{0, 5}));
  EXPECT_EQ(RadiusDistance(pts, r, 100.0, 1), (Indices{0, 2, 5}));
}

TEST(RadiusDistanceTest, UsesBothRadii) {
  std::vector<Point> pts = {Point(0, 0, 0), Point(1, 0, 0), Point(2, 0, 0)};
  // 1 < 0.2 + 0.9: dropped. With a smaller middle radius it stays.
  EXPECT_EQ(RadiusDistance(pts, std::vector<double>{0.2, 0.9, 0.1}, 1.0), (Indices{0, 2}));
  EXPECT_EQ(RadiusDistance(pts, std::vector<double>{0.2, 0.7, 0.1}, 1.0), (Indices{0, 1, 2}));
}

TEST(EnsureMinInteriorTest, AddsFarthestFirst) {
  std::vector<Point> pts = {Point(0, 0, 0), Point(1, 0.1, 0), Point(2, 3, 0), Point(3, 0, 0)};
  Indices kept{0, 3};
  EnsureMinInterior(pts, 1, &kept);
  EXPECT_EQ(kept, (Indices{0, 2, 3}));
  EnsureMinInterior(pts, 1, &kept);  // already enough
  EXPECT_EQ(kept, (Indices{0, 2, 3}));
  EnsureMinInterior(pts, 5, &kept);
  EXPECT_EQ(kept, (Indices{0, 1, 2, 3}));
}

}  // namespace
}  // namespace skeletonlab::algo
