#include "skeletonlab/algo/laplacian.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace skeletonlab::algo {
namespace {

TEST(LaplacianTest, MovesJointsTowardTheirNeighboursMean) {
  std::vector<Point> p = {Point(0, 0, 0), Point(1, 1, 0), Point(2, 0, 0)};
  std::vector<std::uint8_t> fixed(3, 0);
  LaplacianOptions o;
  o.strength = 1;
  LaplacianSmooth(p, {}, fixed, o);
  EXPECT_EQ(p[1], Point(1, 0, 0));
  EXPECT_EQ(p[0], Point(0, 0, 0));  // open ends never move
  EXPECT_EQ(p[2], Point(2, 0, 0));
  p[1] = Point(1, 1, 0);
  o.strength = 0.5;
  LaplacianSmooth(p, {}, fixed, o);
  EXPECT_EQ(p[1], Point(1, 0.5, 0));
}

TEST(LaplacianTest, JacobiUpdateIsOrderIndependent) {
  // Zigzag 0,1,0,1,0 in y: with strength 0.5 one iteration gives
  // y1 = 1 + 0.5 (0 - 1) = 0.5, y2 = 0 + 0.5 (1 - 0) = 0.5, y3 = 0.5.
  std::vector<Point> p;
  for (int i = 0; i < 5; ++i) p.emplace_back(i, i % 2, 0);
  std::vector<std::uint8_t> fixed(5, 0);
  LaplacianOptions o;
  LaplacianSmooth(p, {}, fixed, o);
  EXPECT_EQ(p[1].y(), 0.5);
  EXPECT_EQ(p[2].y(), 0.5);
  EXPECT_EQ(p[3].y(), 0.5);
  // One more iteration: y1 = 0.5 + 0.5 (0.25 - 0.5) = 0.375, y2 = 0.5.
  o.iterations = 1;
  LaplacianSmooth(p, {}, fixed, o);
  EXPECT_EQ(p[1].y(), 0.375);
  EXPECT_EQ(p[2].y(), 0.5);
}

TEST(LaplacianTest, FixedVerticesStay) {
  std::vector<Point> p = {Point(0, 0, 0), Point(1, -1, 0), Point(2, 2, 0), Point(3, 0, 0)};
  std::vector<std::uint8_t> fixed = {0, 0, 1, 0};
  LaplacianOptions o;
  o.iterations = 60;
  LaplacianSmooth(p, {}, fixed, o);
  EXPECT_EQ(p[2], Point(2, 2, 0));
  // Vertex 1 converges to the mean of 0 and 2.
  EXPECT_NEAR((p[1] - Point(1, 1, 0)).norm(), 0, 1e-12);
}

TEST(LaplacianTest, ClosedPolylineHasNoEnds) {
  std::vector<Point> p = {Point(1, 0, 0), Point(0, 1, 0), Point(-1, 0, 0), Point(0, -1, 0)};
  std::vector<std::uint8_t> fixed(4, 0);
  LaplacianOptions o;
  o.closed = true;
  o.strength = 0.5;
  LaplacianSmooth(p, {}, fixed, o);
  EXPECT_EQ(p[0], Point(0.5, 0, 0));
  EXPECT_EQ(p[1], Point(0, 0.5, 0));
  EXPECT_EQ(p[3], Point(0, -0.5, 0));
}

TEST(LaplacianTest, SmoothsRadiiWhenGiven) {
  std::vector<Point> p = {Point(0, 0, 0), Point(1, 0, 0), Point(2, 0, 0)};
  std::vector<double> r = {1, 5, 1};
  std::vector<std::uint8_t> fixed(3, 0);
  LaplacianOptions o;
  LaplacianSmooth(p, r, fixed, o);
  EXPECT_EQ(r, (std::vector<double>{1, 3, 1}));
  EXPECT_EQ(p[1], Point(1, 0, 0));
}

TEST(LaplacianTest, ShortPolylinesAndZeroIterationsChangeNothing) {
  std::vector<Point> two = {Point(0, 0, 0), Point(1, 1, 0)};
  std::vector<std::uint8_t> f2(2, 0);
  LaplacianOptions closed;
  closed.closed = true;
  LaplacianSmooth(two, {}, f2, closed);
  EXPECT_EQ(two[1], Point(1, 1, 0));
  std::vector<Point> p = {Point(0, 0, 0), Point(1, 1, 0), Point(2, 0, 0)};
  std::vector<std::uint8_t> f3(3, 0);
  LaplacianOptions none;
  none.iterations = 0;
  LaplacianSmooth(p, {}, f3, none);
  EXPECT_EQ(p[1], Point(1, 1, 0));
}

}  // namespace
}  // namespace skeletonlab::algo
