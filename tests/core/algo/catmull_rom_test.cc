#include "skeletonlab/algo/catmull_rom.h"

#include <gtest/gtest.h>

#include <cmath>

namespace skeletonlab::algo {
namespace {

TEST(CatmullRomTest, InterpolatesItsInnerControlPointsExactly) {
  Point p0(0, 0, 0), p1(1, 2, 0), p2(3, 1, 1), p3(4, 4, 0);
  EXPECT_EQ(CentripetalCatmullRom(p0, p1, p2, p3, 0), p1);
  EXPECT_EQ(CentripetalCatmullRom(p0, p1, p2, p3, 1), p2);
  Point mid = CentripetalCatmullRom(p0, p1, p2, p3, 0.5);
  EXPECT_TRUE(mid.allFinite());
  EXPECT_GT((mid - p1).norm(), 0.1);
  EXPECT_GT((mid - p2).norm(), 0.1);
}

TEST(CatmullRomTest, EvenlySpacedCollinearPointsGiveTheStraightLine) {
  Point p0(0, 0, 0), p1(1, 0, 0), p2(2, 0, 0), p3(3, 0, 0);
  for (double u : {0.1, 0.25, 0.5, 0.9})
    EXPECT_NEAR((CentripetalCatmullRom(p0, p1, p2, p3, u) - Point(1 + u, 0, 0)).norm(), 0, 1e-12)
        << u;
}

TEST(CatmullRomTest, DegenerateControlPointsNeverDivideByZero) {
  Point a(1, 1, 1), b(2, 1, 1);
  EXPECT_EQ(CentripetalCatmullRom(a, a, a, a, 0.5), a);  // constant segment
  Point q = CentripetalCatmullRom(a, a, b, b, 0.5);      // coincident outer points
  EXPECT_TRUE(q.allFinite());
  EXPECT_NEAR((q - Point(1.5, 1, 1)).norm(), 0, 1e-12);  // reflected: straight
}

// n points on a half circle of the given radius.
std::vector<Point> Circle(int n, double radius) {
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) {
    double a = M_PI * i / (n - 1);  // a half circle
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
  }
  return pts;
}

TEST(CatmullRomTest, SuperSamplingPassesThroughTheOriginalNodes) {
  std::vector<Point> pts = Circle(7, 5);
  std::vector<double> r(pts.size(), 1);
  const double length = PolylineLength(pts);
  // The circle's continuation beyond both ends as outer control points.
  const double step = M_PI / 6;
  std::vector<PolylineSample> out =
      ResampleCatmullRom(pts, r, 801, Point(5 * std::cos(-step), 5 * std::sin(-step), 0),
                         Point(5 * std::cos(M_PI + step), 5 * std::sin(M_PI + step), 0));
  ASSERT_EQ(out.size(), 801u);
  EXPECT_EQ(out.front().position, pts.front());
  EXPECT_EQ(out.back().position, pts.back());
  std::vector<Point> curve;
  for (const auto& smp : out) curve.push_back(smp.position);
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_LT(DistanceToPolyline(pts[i], curve), 1e-4 * length) << "node " << i;
  // A smooth curve through points of a circle stays close to the circle, much
  // closer than the chords of the original polyline (sagitta 5 (1 - cos 15deg)
  // = 0.17).
  double worst = 0;
  for (const Point& q : curve) worst = std::max(worst, std::abs(q.norm() - 5));
  EXPECT_LT(worst, 0.02);
}

TEST(CatmullRomTest, SamplesAreNearlyUniformByArcLength) {
  std::vector<Point> pts = {Point(0, 0, 0), Point(1, 0, 0), Point(5, 1, 0), Point(6, 3, 0),
                            Point(6.5, 7, 1)};
  std::vector<double> r(pts.size(), 0.5);
  std::vector<PolylineSample> out = ResampleCatmullRom(pts, r, 60);
  std::vector<double> gaps;
  for (std::size_t i = 1; i < out.size(); ++i)
    gaps.push_back((out[i].position - out[i - 1].position).norm());
  double mean = 0;
  for (double g : gaps) mean += g;
  mean /= double(gaps.size());
  for (double g : gaps) EXPECT_NEAR(g, mean, 0.05 * mean);
}

TEST(CatmullRomTest, RadiiAreInterpolatedAndEndsExact) {
  std::vector<Point> pts = {Point(0, 0, 0), Point(1, 0, 0), Point(2, 0, 0)};
  std::vector<double> r{1, 2, 5};
  std::vector<PolylineSample> out = ResampleCatmullRom(pts, r, 5);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[0].radius, 1);
  EXPECT_EQ(out[4].radius, 5);
  EXPECT_NEAR(out[2].radius, 2, 1e-9);  // the middle node: straight, evenly spaced
  EXPECT_NEAR((out[2].position - Point(1, 0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR(out[1].radius, 1.5, 1e-9);
}

TEST(CatmullRomTest, OuterControlPointsShapeTheEnds) {
  std::vector<Point> pts = {Point(0, 0, 0), Point(1, 0, 0)};
  std::vector<double> r{1, 1};
  // Without outer points a single segment is straight.
  for (const auto& smp : ResampleCatmullRom(pts, r, 9)) EXPECT_NEAR(smp.position.y(), 0, 1e-12);
  // With neighbours beyond both ends below the segment, it bulges upward.
  std::vector<PolylineSample> bent =
      ResampleCatmullRom(pts, r, 9, Point(-1, -1, 0), Point(2, -1, 0));
  EXPECT_GT(bent[4].position.y(), 0.05);
}

TEST(CatmullRomTest, ZeroLengthFallsBackToIndexSpreading) {
  std::vector<Point> same(2, Point(3, 3, 3));
  std::vector<double> r{0, 2};
  std::vector<PolylineSample> out = ResampleCatmullRom(same, r, 3);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].position, Point(3, 3, 3));
  EXPECT_DOUBLE_EQ(out[1].radius, 1);
}

}  // namespace
}  // namespace skeletonlab::algo
