#include "skeletonlab/algo/ellipse_fit.h"

#include <Eigen/Dense>
#include <cmath>

namespace skeletonlab::algo {

std::optional<Ellipse2> FitEllipse(std::span<const Eigen::Vector2d> points) {
  const std::size_t n = points.size();
  if (n < 6) return std::nullopt;
  // Centre and scale for conditioning.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(n);
  double spread = 0;
  for (const auto& p : points) spread += (p - mean).squaredNorm();
  spread = std::sqrt(spread / static_cast<double>(n));
  if (!(spread > 0) || !std::isfinite(spread)) return std::nullopt;

  // Scatter matrices of the quadratic part [x^2, xy, y^2] and the linear part
  // [x, y, 1] of the design matrix.
  Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero(), s2 = Eigen::Matrix3d::Zero(),
                  s3 = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    Eigen::Vector2d q = (p - mean) / spread;
    Eigen::Vector3d d1(q.x() * q.x(), q.x() * q.y(), q.y() * q.y());
    Eigen::Vector3d d2(q.x(), q.y(), 1.0);
    s1 += d1 * d1.transpose();
    s2 += d1 * d2.transpose();
    s3 += d2 * d2.transpose();
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(s3);
  if (!lu.isInvertible()) return std::nullopt;
  Eigen::Matrix3d t = -lu.inverse() * s2.transpose();
  Eigen::Matrix3d m = s1 + s2 * t;
  // Premultiply by the inverse of the constraint matrix C1 = [[0,0,2],[0,-1,0],[2,0,0]].
  Eigen::Matrix3d reduced;
  reduced.row(0) = m.row(2) / 2;
  reduced.row(1) = -m.row(1);
  reduced.row(2) = m.row(0) / 2;
  Eigen::EigenSolver<Eigen::Matrix3d> eig(reduced);
  if (eig.info() != Eigen::Success) return std::nullopt;
  std::optional<Eigen::Vector3d> a1;
  double best = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(eig.eigenvalues()[i].imag()) > 1e-9 * (1 + std::abs(eig.eigenvalues()[i].real())))
      continue;
    Eigen::Vector3d v = eig.eigenvectors().col(i).real();
    double constraint = 4 * v[0] * v[2] - v[1] * v[1];
    if (constraint > best) {
      best = constraint;
      a1 = v;
    }
  }
  if (!a1) return std::nullopt;
  if ((*a1)[0] + (*a1)[2] < 0) *a1 = -*a1;  // the axis formulas below assume a, c > 0
  Eigen::Vector3d a2 = t * *a1;
  const double a = (*a1)[0], b = (*a1)[1], c = (*a1)[2];
  const double d = a2[0], e = a2[1], f = a2[2];
  const double den = b * b - 4 * a * c;  // < 0 for an ellipse
  if (!(den < 0)) return std::nullopt;

  Ellipse2 out;
  Eigen::Vector2d centre((2 * c * d - b * e) / den, (2 * a * e - b * d) / den);
  double num = 2 * (a * e * e + c * d * d - b * d * e + den * f);
  double root = std::sqrt((a - c) * (a - c) + b * b);
  double r1 = -std::sqrt(num * (a + c + root)) / den;
  double r2 = -std::sqrt(num * (a + c - root)) / den;
  if (!std::isfinite(r1) || !std::isfinite(r2) || !(r1 > 0) || !(r2 > 0) || !centre.allFinite())
    return std::nullopt;
  out.center = mean + spread * centre;
  out.semi_major = spread * std::max(r1, r2);
  out.semi_minor = spread * std::min(r1, r2);
  // Orientation of the axis belonging to r1 (the "+ root" one), then of the major.
  double theta = b == 0 ? (a <= c ? 0.0 : M_PI / 2) : std::atan2(c - a - root, b);
  out.angle = r1 >= r2 ? theta : theta + M_PI / 2;
  return out;
}

}  // namespace skeletonlab::algo
