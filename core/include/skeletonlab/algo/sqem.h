// The sphere that best fits a set of oriented planes, by the spherical quadric
// error metric (SQEM) of Thierry, Guy and Boubekeur (Sphere-Meshes, 2014), and
// the z-score outlier filter that `recenter` SQEM applies first (paper section
// 4.4.2).
//
// For planes (p_i, n_i) with unit outward normals, the sphere (c, r) inside
// them and tangent to all of them satisfies n_i . (c - p_i) + r = 0; the fit
// minimizes sum_i (n_i . (c - p_i) + r)^2, a small linear least-squares
// problem in (c, r). The centre may be confined to an affine subspace (the
// node's plane), and where the planes leave it undetermined (a tube's planes
// say nothing about the axial position) the solution closest to `origin` is
// taken. Pure functions on plain values. O(n).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

namespace skeletonlab::algo {

struct OrientedPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing out of the solid
};

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
};

// The SQEM sphere of `planes` with centre in origin + span(directions)
// (directions: 0 to 3 vectors; empty means the centre is `origin` itself, so
// only the radius is fitted; three independent ones mean free in space).
// nullopt when the planes do not determine the unknowns (fewer planes than
// unknowns, or a rank-deficient system in the radius), or when the fitted
// radius is not positive and finite (no inscribed sphere: never a collapse to
// 0). REQUIRES: directions are linearly independent.
std::optional<Sphere> FitSphereToPlanes(std::span<const OrientedPlane> planes,
                                        const Eigen::Vector3d& origin,
                                        std::span<const Eigen::Vector3d> directions);

// Indices of the values whose z-score |v - mean| / standard deviation is at
// most `limit` (all of them when the deviation is 0). Increasing order.
std::vector<std::size_t> ZScoreInliers(std::span<const double> values, double limit);

}  // namespace skeletonlab::algo
