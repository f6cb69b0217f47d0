#include "skeletonlab/algo/polyline.h"
#include "skeletonlab/interrupt.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <utility>

#include "skeletonlab/status.h"

namespace skeletonlab::algo {

std::vector<double> CumulativeLength(std::span<const Point> points) {
  std::vector<double> out;
  out.reserve(points.size());
  double total = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) total += (points[i] - points[i - 1]).norm();
    out.push_back(total);
  }
  return out;
}

double PolylineLength(std::span<const Point> points) {
  double total = 0;
  for (std::size_t i = 1; i < points.size(); ++i) total += (points[i] - points[i - 1]).norm();
  return total;
}

double PointSegmentDistance(const Point& p, const Point& a, const Point& b) {
  Point ab = b - a;
  double len2 = ab.squaredNorm();
  if (len2 == 0) return (p - a).norm();
  double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double DistanceToPolyline(const Point& p, std::span<const Point> points) {
  SKL_CHECK(!points.empty());
  if (points.size() == 1) return (p - points[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    best = std::min(best, PointSegmentDistance(p, points[i], points[i + 1]));
  return best;
}

std::vector<PolylineSample> ResampleByArcLength(std::span<const Point> points,
                                                std::span<const double> radii, std::size_t count) {
  SKL_CHECK(points.size() == radii.size() && !points.empty() && count >= 1);
  std::vector<PolylineSample> out;
  out.reserve(count);
  const std::size_t n = points.size();
  if (count == 1 || n == 1) {
    out.assign(count, PolylineSample{points[0], radii[0]});
    return out;
  }
  std::vector<double> cum = CumulativeLength(points);
  const double total = cum.back();
  if (total <= 0) {
    // Zero length: spread over vertex indices (radii may still differ).
    for (std::size_t j = 0; j < count; ++j) {
      PollInterrupt();
      double u = double(j) * double(n - 1) / double(count - 1);
      std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), n - 2);
      double t = u - double(i);
      out.push_back({points[i], (1 - t) * radii[i] + t * radii[i + 1]});
    }
    out.back() = {points[n - 1], radii[n - 1]};
    return out;
  }
  out.push_back({points[0], radii[0]});
  std::size_t seg = 0;  // current segment: cum[seg] <= target <= cum[seg + 1]
  for (std::size_t j = 1; j + 1 < count; ++j) {
    PollInterrupt();
    double target = total * double(j) / double(count - 1);
    while (seg + 2 < n && cum[seg + 1] < target) ++seg;
    double len = cum[seg + 1] - cum[seg];
    double t = len > 0 ? std::clamp((target - cum[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back({points[seg] + t * (points[seg + 1] - points[seg]),
                   (1 - t) * radii[seg] + t * radii[seg + 1]});
  }
  out.push_back({points[n - 1], radii[n - 1]});
  return out;
}

std::vector<std::size_t> DistributeSamples(std::span<const double> lengths,
                                           std::span<const std::size_t> minimum,
                                           std::size_t total) {
  SKL_CHECK(lengths.size() == minimum.size());
  const std::size_t k = lengths.size();
  std::vector<std::size_t> out(minimum.begin(), minimum.end());
  std::size_t given = 0;
  for (std::size_t m : out) given += m;
  SKL_CHECK(total >= given);
  std::size_t left = total - given;
  if (left == 0 || k == 0) {
    SKL_CHECK(left == 0 || k > 0);
    return out;
  }
  bool any_length = std::any_of(lengths.begin(), lengths.end(), [](double l) { return l > 0; });
  if (!any_length) {
    for (std::size_t j = 0; j < left; ++j) ++out[j % k];
    return out;
  }
  // Largest current spacing first; ties to the lower index.
  using Entry = std::pair<double, std::size_t>;
  auto less = [](const Entry& x, const Entry& y) {
    if (x.first != y.first) return x.first < y.first;
    return x.second > y.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(less)> queue(less);
  for (std::size_t i = 0; i < k; ++i)
    if (lengths[i] > 0) queue.push({lengths[i] / double(out[i] + 1), i});
  for (std::size_t j = 0; j < left; ++j) {
    auto [spacing, i] = queue.top();
    queue.pop();
    ++out[i];
    queue.push({lengths[i] / double(out[i] + 1), i});
  }
  return out;
}

}  // namespace skeletonlab::algo
