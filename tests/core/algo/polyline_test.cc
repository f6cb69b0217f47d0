#include "skeletonlab/algo/polyline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace skeletonlab::algo {
namespace {

// An L: 3 along x, then 4 along y (length 7).
std::vector<Point> LShape() { return {Point(0, 0, 0), Point(3, 0, 0), Point(3, 4, 0)}; }

TEST(PolylineTest, CumulativeLengthAndLength) {
  std::vector<Point> l = LShape();
  EXPECT_EQ(CumulativeLength(l), (std::vector<double>{0, 3, 7}));
  EXPECT_EQ(PolylineLength(l), 7);
  EXPECT_TRUE(CumulativeLength({}).empty());
  EXPECT_EQ(PolylineLength(std::vector<Point>{Point(1, 2, 3)}), 0);
}

TEST(PolylineTest, PointSegmentDistance) {
  Point a(0, 0, 0), b(2, 0, 0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance(Point(1, 1, 0), a, b), 1);   // projects inside
  EXPECT_DOUBLE_EQ(PointSegmentDistance(Point(-3, 4, 0), a, b), 5);  // beyond a
  EXPECT_DOUBLE_EQ(PointSegmentDistance(Point(5, 0, 4), a, b), 5);   // beyond b
  EXPECT_DOUBLE_EQ(PointSegmentDistance(Point(0, 3, 4), a, a), 5);   // degenerate segment
}

TEST(PolylineTest, DistanceToPolyline) {
  std::vector<Point> l = LShape();
  EXPECT_DOUBLE_EQ(DistanceToPolyline(Point(4, 2, 0), l), 1);
  EXPECT_DOUBLE_EQ(DistanceToPolyline(Point(1.5, -2, 0), l), 2);
  EXPECT_DOUBLE_EQ(DistanceToPolyline(Point(0, 0, 2), std::vector<Point>{Point(0, 0, 0)}), 2);
}

TEST(PolylineTest, ResamplesUniformlyByArcLengthWithInterpolatedRadii) {
  std::vector<Point> l = LShape();
  std::vector<double> r{1, 4, 0};
  std::vector<PolylineSample> out = ResampleByArcLength(l, r, 8);  // spacing 1
  ASSERT_EQ(out.size(), 8u);
  const Point expected[] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0},
                            {3, 1, 0}, {3, 2, 0}, {3, 3, 0}, {3, 4, 0}};
  const double expected_r[] = {1, 2, 3, 4, 3, 2, 1, 0};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR((out[i].position - expected[i]).norm(), 0, 1e-12) << i;
    EXPECT_NEAR(out[i].radius, expected_r[i], 1e-12) << i;
  }
  // The ends are copied exactly.
  EXPECT_EQ(out.front().position, l.front());
  EXPECT_EQ(out.back().position, l.back());
  EXPECT_EQ(out.back().radius, 0);
}

TEST(PolylineTest, SmallCounts) {
  std::vector<Point> l = LShape();
  std::vector<double> r{1, 2, 3};
  std::vector<PolylineSample> two = ResampleByArcLength(l, r, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].position, l[0]);
  EXPECT_EQ(two[1].position, l[2]);
  EXPECT_EQ(two[1].radius, 3);
  std::vector<PolylineSample> one = ResampleByArcLength(l, r, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].position, l[0]);
  // The midpoint of the L by arc length is at (3, 0.5).
  std::vector<PolylineSample> three = ResampleByArcLength(l, r, 3);
  EXPECT_NEAR((three[1].position - Point(3, 0.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(three[1].radius, 2 + 0.5 / 4, 1e-12);
}

TEST(PolylineTest, ZeroLengthPolylineSpreadsOverIndices) {
  std::vector<Point> same(3, Point(1, 1, 1));
  std::vector<double> r{0, 1, 2};
  std::vector<PolylineSample> out = ResampleByArcLength(same, r, 5);
  ASSERT_EQ(out.size(), 5u);
  for (const auto& smp : out) EXPECT_EQ(smp.position, Point(1, 1, 1));
  EXPECT_DOUBLE_EQ(out[1].radius, 0.5);
  EXPECT_DOUBLE_EQ(out[2].radius, 1);
  EXPECT_DOUBLE_EQ(out[4].radius, 2);
}

TEST(PolylineTest, SuperSamplingStaysOnThePolyline) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-5, 5);
  std::vector<Point> pts;
  std::vector<double> r;
  for (int i = 0; i < 12; ++i) {
    pts.emplace_back(c(rng), c(rng), c(rng));
    r.push_back(1 + i);
  }
  std::vector<PolylineSample> out = ResampleByArcLength(pts, r, 500);
  double spacing = PolylineLength(pts) / 499;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_LT(DistanceToPolyline(out[i].position, pts), 1e-9) << i;
    EXPECT_GE(out[i].radius, 1 - 1e-12);
    EXPECT_LE(out[i].radius, 12 + 1e-12);
    // Consecutive samples are never farther apart than the arc-length spacing.
    if (i > 0) {
      EXPECT_LE((out[i].position - out[i - 1].position).norm(), spacing + 1e-9);
    }
  }
}

TEST(DistributeSamplesTest, ProportionalToLength) {
  std::vector<double> len{1, 3};
  std::vector<std::size_t> none{0, 0};
  // Four samples over lengths 1 and 3: spacing 0.5 and 0.75 (the best split).
  EXPECT_EQ(DistributeSamples(len, none, 4), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(DistributeSamples(len, none, 0), (std::vector<std::size_t>{0, 0}));
}

TEST(DistributeSamplesTest, TiesGoToTheLowerIndex) {
  std::vector<double> len{2, 2};
  std::vector<std::size_t> none{0, 0};
  EXPECT_EQ(DistributeSamples(len, none, 1), (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(DistributeSamples(len, none, 3), (std::vector<std::size_t>{2, 1}));
}

TEST(DistributeSamplesTest, RespectsMinimums) {
  std::vector<double> len{1, 10};
  std::vector<std::size_t> min{2, 0};
  EXPECT_EQ(DistributeSamples(len, min, 3), (std::vector<std::size_t>{2, 1}));
  EXPECT_EQ(DistributeSamples(len, min, 2), (std::vector<std::size_t>{2, 0}));
}

TEST(DistributeSamplesTest, ZeroLengthPieces) {
  std::vector<std::size_t> none{0, 0};
  // Only the piece with length receives samples.
  EXPECT_EQ(DistributeSamples(std::vector<double>{0, 5}, none, 2),
            (std::vector<std::size_t>{0, 2}));
  // All zero: round robin.
  EXPECT_EQ(DistributeSamples(std::vector<double>{0, 0}, none, 3),
            (std::vector<std::size_t>{2, 1}));
}

}  // namespace
}  // namespace skeletonlab::algo
