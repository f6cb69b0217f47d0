#include "skeletonlab/algo/sqem.h"

#include <Eigen/Dense>
#include <cmath>

namespace skeletonlab::algo {

std::optional<Sphere> FitSphereToPlanes(std::span<const OrientedPlane> planes,
                                        const Eigen::Vector3d& origin,
                                        std::span<const Eigen::Vector3d> directions) {
  const int k = static_cast<int>(directions.size());
  if (k > 3 || planes.size() < static_cast<std::size_t>(k + 1)) return std::nullopt;
  // Unknowns x = (t_1 .. t_k, r) with c = origin + sum t_j directions[j]:
  // row i: [n_i . d_1, .., n_i . d_k, 1] x = n_i . (p_i - origin).
  Eigen::MatrixXd a(planes.size(), k + 1);
  Eigen::VectorXd rhs(planes.size());
  double scale = 0;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const OrientedPlane& pl = planes[i];
    for (int j = 0; j < k; ++j) a(i, j) = pl.normal.dot(directions[j]);
    a(i, k) = 1.0;
    rhs(i) = pl.normal.dot(pl.point - origin);
    scale = std::max(scale, (pl.point - origin).norm());
  }
  if (!a.allFinite() || !rhs.allFinite()) return std::nullopt;
  // Minimum-norm least squares: undetermined directions keep the centre at
  // the origin. The radius itself must be determined.
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
  cod.setThreshold(1e-9);
  Eigen::VectorXd x = cod.solve(rhs);
  // The radius is determined when the column of ones is not in the span of
  // the other columns: removing it lowers the rank.
  if (k > 0) {
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> without(a.leftCols(k));
    without.setThreshold(1e-9);
    if (without.rank() == cod.rank()) return std::nullopt;
  }
  Sphere out;
  out.center = origin;
  for (int j = 0; j < k; ++j) out.center += x(j) * directions[j];
  out.radius = x(k);
  if (!out.center.allFinite() || !std::isfinite(out.radius) || !(out.radius > 1e-12 * scale))
    return std::nullopt;
  return out;
}

std::vector<std::size_t> ZScoreInliers(std::span<const double> values, double limit) {
  std::vector<std::size_t> out;
  if (values.empty()) return out;
  double mean = 0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double var = 0;
  for (double v : values) var += (v - mean) * (v - mean);
  double sd = std::sqrt(var / static_cast<double>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!(sd > 0) || std::abs(values[i] - mean) <= limit * sd) out.push_back(i);
  return out;
}

}  // namespace skeletonlab::algo
