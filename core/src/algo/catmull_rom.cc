#include "skeletonlab/algo/catmull_rom.h"
#include "skeletonlab/interrupt.h"

#include <algorithm>
#include <cmath>

#include "skeletonlab/status.h"

namespace skeletonlab::algo {

namespace {

constexpr double kAlpha = 0.5;  // centripetal

// Knot interval for the chord p-q.
double Interval(const Point& p, const Point& q) { return std::pow((q - p).norm(), kAlpha); }

}  // namespace

Point CentripetalCatmullRom(const Point& p0_in, const Point& p1, const Point& p2,
                            const Point& p3_in, double u) {
  if (u <= 0) return p1;
  if (u >= 1) return p2;
  const double d12 = Interval(p1, p2);
  if (d12 == 0) return p1;
  Point p0 = p0_in, p3 = p3_in;
  double d01 = Interval(p0, p1);
  if (d01 == 0) {
    p0 = 2 * p1 - p2;
    d01 = d12;
  }
  double d23 = Interval(p2, p3);
  if (d23 == 0) {
    p3 = 2 * p2 - p1;
    d23 = d12;
  }
  const double t0 = 0, t1 = d01, t2 = t1 + d12, t3 = t2 + d23;
  const double t = t1 + u * d12;
  Point a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
  Point a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
  Point a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
  Point b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
  Point b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
  return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

std::vector<PolylineSample> ResampleCatmullRom(std::span<const Point> points,
                                               std::span<const double> radii, std::size_t count,
                                               const std::optional<Point>& before,
                                               const std::optional<Point>& after,
                                               int subdivisions) {
  SKL_CHECK(points.size() == radii.size() && !points.empty() && count >= 1 && subdivisions >= 1);
  const std::size_t n = points.size();
  if (n < 2 || count < 2 || PolylineLength(points) <= 0)
    return ResampleByArcLength(points, radii, count);

  auto control = [&](std::ptrdiff_t i) -> Point {
    if (i < 0) return before ? *before : Point(2 * points[0] - points[1]);
    if (i >= std::ptrdiff_t(n)) return after ? *after : Point(2 * points[n - 1] - points[n - 2]);
    return points[static_cast<std::size_t>(i)];
  };
  auto eval = [&](std::size_t seg, double u) {
    auto i = std::ptrdiff_t(seg);
    return CentripetalCatmullRom(control(i - 1), control(i), control(i + 1), control(i + 2), u);
  };

  // Arc-length table: entry seg * sub + k is the length up to (seg, k / sub).
  const std::size_t sub = static_cast<std::size_t>(subdivisions);
  std::vector<double> table;
  table.reserve((n - 1) * sub + 1);
  table.push_back(0);
  Point prev = points[0];
  for (std::size_t seg = 0; seg + 1 < n; ++seg) {
    for (std::size_t k = 1; k <= sub; ++k) {
      PollInterrupt();
      Point q = eval(seg, double(k) / double(sub));
      table.push_back(table.back() + (q - prev).norm());
      prev = q;
    }
  }
  const double total = table.back();

  std::vector<PolylineSample> out;
  out.reserve(count);
  out.push_back({points[0], radii[0]});
  std::size_t pos = 0;  // table[pos] <= target <= table[pos + 1]
  for (std::size_t j = 1; j + 1 < count; ++j) {
    PollInterrupt();
    double target = total * double(j) / double(count - 1);
    while (pos + 2 < table.size() && table[pos + 1] < target) ++pos;
    double step = table[pos + 1] - table[pos];
    double frac = step > 0 ? std::clamp((target - table[pos]) / step, 0.0, 1.0) : 0.0;
    std::size_t seg = pos / sub;
    double u = (double(pos % sub) + frac) / double(sub);
    out.push_back({eval(seg, u), (1 - u) * radii[seg] + u * radii[seg + 1]});
  }
  out.push_back({points[n - 1], radii[n - 1]});
  return out;
}

}  // namespace skeletonlab::algo
