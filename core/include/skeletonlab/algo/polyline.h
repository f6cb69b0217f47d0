// Polylines with a radius per vertex: arc length, distances, and arc-length
// resampling of positions and radii (the resampling of `resample`,
// docs/architecture.md, "Branch mode"; paper section 4.3.4).
//
// Pure functions on plain arrays: `points[i]` is vertex i (model units) and,
// where given, `radii[i]` its ball radius (model units, >= 0). Nothing here
// knows about node ids or skeletons.
//
// Costs: O(n) in the number of vertices, plus O(count) for the output.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

namespace skeletonlab::algo {

using Point = Eigen::Vector3d;

// A point of a resampled polyline and its interpolated radius.
struct PolylineSample {
  Point position = Point::Zero();
  double radius = 0.0;
};

// Cumulative arc length: result[0] = 0, result[i] = length of points[0..i].
// Empty for empty input.
std::vector<double> CumulativeLength(std::span<const Point> points);

// Total length of the polyline (0 for fewer than two points).
double PolylineLength(std::span<const Point> points);

// Euclidean distance from `p` to the segment a-b (to `a` when a == b).
double PointSegmentDistance(const Point& p, const Point& a, const Point& b);

// Distance from `p` to the nearest point of the polyline (to points[0] when it
// has one point). REQUIRES: !points.empty().
double DistanceToPolyline(const Point& p, std::span<const Point> points);

// `count` samples spaced uniformly by arc length along the polyline, the first
// and the last exactly at points.front() and points.back() (with their radii).
// Every sample lies on the polyline; its radius is interpolated linearly by arc
// length between the radii of the two vertices around it. When the polyline
// has zero length the samples are spread uniformly over the vertex indices
// instead (all at the same position). count == 1 gives the first vertex.
// REQUIRES: points.size() == radii.size(), !points.empty(), count >= 1.
std::vector<PolylineSample> ResampleByArcLength(std::span<const Point> points,
                                                std::span<const double> radii, std::size_t count);

// How many new samples each of several consecutive pieces of a curve receives
// when `total` samples are shared out so that the spacing (length / (samples +
// 1)) is as even as possible: every piece gets at least `minimum[k]`, then each
// further sample goes to the piece with the currently largest spacing (ties to
// the lower index). Pieces of zero length receive only their minimum unless all
// pieces have zero length, in which case samples go round-robin.
// REQUIRES: lengths.size() == minimum.size(), lengths >= 0, and
// total >= sum(minimum). O(total log k).
std::vector<std::size_t> DistributeSamples(std::span<const double> lengths,
                                           std::span<const std::size_t> minimum, std::size_t total);

}  // namespace skeletonlab::algo
