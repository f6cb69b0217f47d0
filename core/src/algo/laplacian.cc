#include "skeletonlab/algo/laplacian.h"
#include "skeletonlab/interrupt.h"

#include <vector>

#include "skeletonlab/status.h"

namespace skeletonlab::algo {

void LaplacianSmooth(std::span<Point> points, std::span<double> radii,
                     std::span<const std::uint8_t> fixed, const LaplacianOptions& options) {
  const std::size_t n = points.size();
  SKL_CHECK(fixed.size() == n && (radii.empty() || radii.size() == n));
  SKL_CHECK(options.iterations >= 0 && options.strength >= 0 && options.strength <= 1);
  if (n < 3 || options.iterations == 0 || options.strength == 0) return;
  const bool with_radii = !radii.empty();
  const double lambda = options.strength;
  std::vector<Point> p(points.begin(), points.end());
  std::vector<double> r(radii.begin(), radii.end());
  std::vector<Point> next_p = p;
  std::vector<double> next_r = r;
  auto moves = [&](std::size_t i) {
    if (fixed[i]) return false;
    return options.closed || (i != 0 && i + 1 != n);
  };
  for (int it = 0; it < options.iterations; ++it) {
    for (std::size_t i = 0; i < n; ++i) {
      PollInterrupt();
      if (!moves(i)) continue;
      std::size_t prev = i == 0 ? n - 1 : i - 1;
      std::size_t next = i + 1 == n ? 0 : i + 1;
      next_p[i] = p[i] + lambda * (0.5 * (p[prev] + p[next]) - p[i]);
      if (with_radii) next_r[i] = r[i] + lambda * (0.5 * (r[prev] + r[next]) - r[i]);
    }
    std::swap(p, next_p);
    std::swap(r, next_r);
    // Fixed vertices keep their values in both buffers.
  }
  for (std::size_t i = 0; i < n; ++i) {
    points[i] = p[i];
    if (with_radii) radii[i] = r[i];
  }
}

}  // namespace skeletonlab::algo
