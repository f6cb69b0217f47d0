// Direct least-squares ellipse fit (Fitzgibbon, Pilu and Fisher 1999, in the
// numerically stable form of Halir and Flusser 1998), used by `recenter`
// ELLIPSE_FIT (paper section 4.4.2) on the points of a plane section.
//
// Pure function on plain 2D points (any units); the conic is constrained to
// be an ellipse (4ac - b^2 = 1), so the fit never returns a hyperbola or a
// parabola. Points are centred and scaled before fitting. O(n).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

namespace skeletonlab::algo {

struct Ellipse2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double semi_major = 0;  // same units as the points, > 0
  double semi_minor = 0;  // <= semi_major, > 0
  double angle = 0;       // of the major axis from the x axis, radians
};

// The ellipse that best fits `points` in the algebraic least-squares sense.
// nullopt when fewer than 6 points are given, or they do not determine an
// ellipse (collinear points, a degenerate or non-finite result).
std::optional<Ellipse2> FitEllipse(std::span<const Eigen::Vector2d> points);

}  // namespace skeletonlab::algo
