// Laplacian smoothing of a polyline's vertices (and optionally their radii):
// the `smooth` operation (docs/architecture.md, "Branch mode") on one branch.
//
// Each iteration moves every free vertex towards the mean of its two
// neighbours by `strength`: p_i <- p_i + strength * ((p_{i-1} + p_{i+1}) / 2 -
// p_i), all vertices updated from the previous iteration's values (Jacobi), so
// the result does not depend on the order of the vertices. Radii, when given,
// get the same update. Pure function on plain arrays, in place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "skeletonlab/algo/polyline.h"

namespace skeletonlab::algo {

struct LaplacianOptions {
  int iterations = 1;     // >= 0; 0 leaves everything as it is
  double strength = 0.5;  // in [0, 1]: 0 moves nothing, 1 moves to the neighbours' mean
  // Closed polyline: vertex 0 and vertex n-1 are neighbours (the first vertex is
  // not repeated at the end). Open: the first and the last vertex never move.
  bool closed = false;
};

// `fixed[i] != 0` keeps vertex i (position and radius) where it is. `radii`
// may be empty (positions only). A polyline with fewer than three vertices (or,
// closed, fewer than three) is left as it is.
// REQUIRES: fixed.size() == points.size(); radii empty or of the same size;
// options.iterations >= 0; strength in [0, 1]. O(iterations x n).
void LaplacianSmooth(std::span<Point> points, std::span<double> radii,
                     std::span<const std::uint8_t> fixed, const LaplacianOptions& options);

}  // namespace skeletonlab::algo
