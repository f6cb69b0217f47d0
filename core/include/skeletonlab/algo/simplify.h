// Polyline simplification that keeps a subset of the original vertices: the two
// `approximate` methods (docs/architecture.md, "Branch mode"; paper
// section 4.3.5).
//
// Pure functions on plain arrays. Each returns the indices of the vertices it
// keeps, sorted, always including the first and the last. `min_interior` asks
// for at least that many kept interior vertices (callers use it where dropping
// everything would create a duplicate link or a self-link); extra vertices are
// added in Douglas-Peucker order (the vertex farthest from the chord of the
// kept vertices around it first; on ties the one nearest the middle of that
// stretch).
//
// Distances are Euclidean, in model units. Deviation from a chord is the
// distance to the chord's segment, so a closed stretch (first == last point)
// measures distance to that point and never divides by zero.
//
// Costs: RadiusDistance O(n); DouglasPeucker O(n log n) on typical input,
// O(n^2) worst case (as every Douglas-Peucker: a chord is rescanned when it is
// split).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "skeletonlab/algo/polyline.h"

namespace skeletonlab::algo {

// Douglas-Peucker: keeps the vertex farthest from the chord of its stretch
// while that distance exceeds `tolerance` (model units, >= 0), recursively.
// A straight polyline keeps only its ends (plus `min_interior`).
// REQUIRES: tolerance >= 0 (not NaN).
std::vector<std::size_t> DouglasPeucker(std::span<const Point> points, double tolerance,
                                        std::size_t min_interior = 0);

// The paper's radius-distance heuristic: walks from the first vertex and drops
// every interior vertex whose distance to the last kept vertex is below
// scale x (its radius + that vertex's radius). The last vertex is always kept.
// REQUIRES: points.size() == radii.size(), scale >= 0 (not NaN).
std::vector<std::size_t> RadiusDistance(std::span<const Point> points,
                                        std::span<const double> radii, double scale,
                                        std::size_t min_interior = 0);

// Adds vertices to `kept` (sorted indices that include 0 and n-1) in
// Douglas-Peucker order until it holds at least `min_interior` interior
// vertices, or all of them.
void EnsureMinInterior(std::span<const Point> points, std::size_t min_interior,
                       std::vector<std::size_t>* kept);

}  // namespace skeletonlab::algo
