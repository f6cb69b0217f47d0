// Centripetal Catmull-Rom curves through a polyline's vertices, and arc-length
// resampling along them: the smooth variant of `resample`
// (docs/architecture.md, "Branch mode"), for super-sampling a branch into a
// smooth curve that passes through its original nodes.
//
// Centripetal parametrization (alpha = 0.5, Barry-Goldman evaluation): no
// cusps or self-intersections within a segment, and the curve interpolates
// every vertex. The curve between vertices i and i+1 uses i-1 and i+2 as outer
// control points; at the two ends of the polyline the caller may give the
// neighbours beyond them (`before`, `after`: for a piece of a longer curve, so
// that pieces join with a continuous tangent), otherwise the end vertex is
// reflected (2 p0 - p1), which gives a natural, straight start.
//
// Degenerate input is handled, never divided by: coincident vertices give a
// constant segment, a coincident outer control point is replaced by the
// reflection.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "skeletonlab/algo/polyline.h"

namespace skeletonlab::algo {

// The point at parameter u in [0, 1] of the centripetal Catmull-Rom segment
// from p1 (u = 0, returned exactly) to p2 (u = 1, returned exactly), with outer
// control points p0 and p3.
Point CentripetalCatmullRom(const Point& p0, const Point& p1, const Point& p2, const Point& p3,
                            double u);

// `count` samples spaced (approximately, to the arc-length table's accuracy)
// uniformly by arc length along the centripetal Catmull-Rom curve through
// `points`: the first and last exactly at the end vertices with their radii,
// every sample exactly on the curve. Radii are interpolated linearly in the
// segment parameter between the two vertices around the sample. The arc
// length is tabulated with `subdivisions` chords per segment (default 16,
// >= 1). A polyline of zero length is handled as in ResampleByArcLength.
// REQUIRES: points.size() == radii.size(), !points.empty(), count >= 1,
// subdivisions >= 1.
std::vector<PolylineSample> ResampleCatmullRom(std::span<const Point> points,
                                               std::span<const double> radii, std::size_t count,
                                               const std::optional<Point>& before = std::nullopt,
                                               const std::optional<Point>& after = std::nullopt,
                                               int subdivisions = 16);

}  // namespace skeletonlab::algo
