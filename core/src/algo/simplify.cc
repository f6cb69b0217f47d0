#include "skeletonlab/algo/simplify.h"
#include "skeletonlab/interrupt.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <queue>

#include "skeletonlab/status.h"

namespace skeletonlab::algo {

namespace {

// The vertex of the open stretch (lo, hi) farthest from the segment lo-hi.
struct Candidate {
  double deviation = -1;
  std::size_t centrality = 0;  // |2 i - lo - hi|: smaller is nearer the middle
  std::size_t index = 0;
};

bool Before(const Candidate& x, const Candidate& y) {  // x is a worse pick than y
  if (x.deviation != y.deviation) return x.deviation < y.deviation;
  if (x.centrality != y.centrality) return x.centrality > y.centrality;
  return x.index > y.index;
}

Candidate Farthest(std::span<const Point> points, std::size_t lo, std::size_t hi) {
  Candidate best;
  for (std::size_t i = lo + 1; i < hi; ++i) {
    PollInterrupt();
    Candidate c{PointSegmentDistance(points[i], points[lo], points[hi]),
                static_cast<std::size_t>(
                    std::llabs(static_cast<long long>(2 * i) - static_cast<long long>(lo + hi))),
                i};
    if (best.deviation < 0 || Before(best, c)) best = c;
  }
  return best;
}

// Splits stretches of `kept` in Douglas-Peucker order while the farthest vertex
// deviates by more than `tolerance` or fewer than `min_interior` interior
// vertices are kept.
void Refine(std::span<const Point> points, double tolerance, std::size_t min_interior,
            std::vector<std::size_t>* kept) {
  struct Stretch {
    Candidate pick;
    std::size_t lo, hi;
  };
  auto worse = [](const Stretch& x, const Stretch& y) { return Before(x.pick, y.pick); };
  std::priority_queue<Stretch, std::vector<Stretch>, decltype(worse)> queue(worse);
  auto push = [&](std::size_t lo, std::size_t hi) {
    if (hi > lo + 1) queue.push({Farthest(points, lo, hi), lo, hi});
  };
  for (std::size_t k = 0; k + 1 < kept->size(); ++k) push((*kept)[k], (*kept)[k + 1]);
  std::size_t interior = kept->size() >= 2 ? kept->size() - 2 : 0;
  std::vector<std::size_t> added;
  while (!queue.empty()) {
    PollInterrupt();
    Stretch top = queue.top();
    if (!(top.pick.deviation > tolerance) && interior >= min_interior) break;
    queue.pop();
    added.push_back(top.pick.index);
    ++interior;
    push(top.lo, top.pick.index);
    push(top.pick.index, top.hi);
  }
  if (added.empty()) return;
  kept->insert(kept->end(), added.begin(), added.end());
  std::sort(kept->begin(), kept->end());
}

std::vector<std::size_t> Ends(std::size_t n) {
  if (n == 0) return {};
  if (n == 1) return {0};
  return {0, n - 1};
}

}  // namespace

std::vector<std::size_t> DouglasPeucker(std::span<const Point> points, double tolerance,
                                        std::size_t min_interior) {
  SKL_CHECK(tolerance >= 0);
  std::vector<std::size_t> kept = Ends(points.size());
  Refine(points, tolerance, min_interior, &kept);
  return kept;
}

std::vector<std::size_t> RadiusDistance(std::span<const Point> points,
                                        std::span<const double> radii, double scale,
                                        std::size_t min_interior) {
  SKL_CHECK(points.size() == radii.size() && scale >= 0);
  const std::size_t n = points.size();
  if (n <= 2) return Ends(n);
  std::vector<std::size_t> kept{0};
  std::size_t last = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    double threshold = scale * (radii[i] + radii[last]);
    if ((points[i] - points[last]).norm() < threshold) continue;
    kept.push_back(i);
    last = i;
  }
  kept.push_back(n - 1);
  EnsureMinInterior(points, min_interior, &kept);
  return kept;
}

void EnsureMinInterior(std::span<const Point> points, std::size_t min_interior,
                       std::vector<std::size_t>* kept) {
  SKL_CHECK(kept->size() >= 2 || points.size() <= 1);
  Refine(points, std::numeric_limits<double>::infinity(), min_interior, kept);
}

}  // namespace skeletonlab::algo
