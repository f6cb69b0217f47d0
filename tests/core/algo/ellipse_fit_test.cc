#include "skeletonlab/algo/ellipse_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace skeletonlab::algo {
namespace {

std::vector<Eigen::Vector2d> EllipsePoints(const Eigen::Vector2d& c, double a, double b,
                                           double angle, int n, double from = 0,
                                           double to = 2 * std::numbers::pi) {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i < n; ++i) {
    double t = from + (to - from) * i / n;
    Eigen::Vector2d local(a * std::cos(t), b * std::sin(t));
    Eigen::Vector2d rotated(std::cos(angle) * local.x() - std::sin(angle) * local.y(),
                            std::sin(angle) * local.x() + std::cos(angle) * local.y());
    out.push_back(c + rotated);
  }
  return out;
}

TEST(EllipseFitTest, ExactOnExactPoints) {
  for (double scale : {1e-4, 1.0, 1e5}) {
    Eigen::Vector2d c(3 * scale, -2 * scale);
    std::vector<Eigen::Vector2d> pts = EllipsePoints(c, 2 * scale, 0.5 * scale, 0.6, 40);
    std::optional<Ellipse2> e = FitEllipse(pts);
    ASSERT_TRUE(e) << scale;
    EXPECT_NEAR((e->center - c).norm(), 0, 1e-9 * scale);
    EXPECT_NEAR(e->semi_major, 2 * scale, 1e-9 * scale);
    EXPECT_NEAR(e->semi_minor, 0.5 * scale, 1e-9 * scale);
    EXPECT_NEAR(std::remainder(e->angle - 0.6, std::numbers::pi), 0, 1e-9);
  }
  // A circle, and an arc of a quarter turn only (the direct fit still finds it).
  std::optional<Ellipse2> circle = FitEllipse(EllipsePoints({1, 1}, 3, 3, 0, 12));
  ASSERT_TRUE(circle);
  EXPECT_NEAR((circle->center - Eigen::Vector2d(1, 1)).norm(), 0, 1e-9);
  EXPECT_NEAR(circle->semi_minor, 3, 1e-9);
  std::optional<Ellipse2> arc =
      FitEllipse(EllipsePoints({0, 0}, 4, 2, 0.3, 20, 0, std::numbers::pi / 2));
  ASSERT_TRUE(arc);
  EXPECT_NEAR(arc->center.norm(), 0, 1e-6);
}

TEST(EllipseFitTest, NoisyPointsStayClose) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<Eigen::Vector2d> pts = EllipsePoints({5, 5}, 2, 1, 1.0, 200);
  for (auto& p : pts) p += Eigen::Vector2d(noise(rng), noise(rng));
  std::optional<Ellipse2> e = FitEllipse(pts);
  ASSERT_TRUE(e);
  EXPECT_NEAR((e->center - Eigen::Vector2d(5, 5)).norm(), 0, 0.01);
  EXPECT_NEAR(e->semi_major, 2, 0.02);
}

TEST(EllipseFitTest, DegenerateInputs) {
  EXPECT_FALSE(FitEllipse(EllipsePoints({0, 0}, 1, 1, 0, 5)));  // too few
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 10; ++i) line.push_back({i * 1.0, 2 * i + 1.0});
  EXPECT_FALSE(FitEllipse(line));
  std::vector<Eigen::Vector2d> same(10, Eigen::Vector2d(1, 1));
  EXPECT_FALSE(FitEllipse(same));
}

}  // namespace
}  // namespace skeletonlab::algo
