#include "ops/mesh_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace skeletonlab::ops::mesh_internal {
namespace {

double SegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  Vec3 ab = b - a;
  double len2 = ab.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

template <typename F>
void ForEachSegment(const SectionCurve& c, F&& f) {
  const std::size_t n = c.points.size();
  if (n < 2) return;
  for (std::size_t i = 0; i + 1 < n; ++i) f(c.points[i], c.points[i + 1]);
  if (c.closed && n > 2) f(c.points[n - 1], c.points[0]);
}

}  // namespace

std::vector<Vec3> PlaneNormals(const Skeleton& s, NodeId id, const PositionOf& position) {
  std::vector<Vec3> out;
  std::span<const NodeId> nb = s.Neighbors(id);
  const Vec3& p = position(id);
  auto unit = [](const Vec3& v, Vec3* u) {
    double n = v.norm();
    if (!(n > 0) || !std::isfinite(n)) return false;
    *u = v / n;
    return true;
  };
  Vec3 u, w;
  if (nb.size() == 1) {
    if (unit(p - position(nb[0]), &u)) out.push_back(u);
  } else if (nb.size() == 2) {
    bool has_u = unit(p - position(nb[0]), &u);
    bool has_w = unit(position(nb[1]) - p, &w);
    if (has_u && has_w) {
      Vec3 sum;
      out.push_back(unit(u + w, &sum) ? sum : u);  // u when the two cancel (a hairpin)
    } else if (has_u || has_w) {
      out.push_back(has_u ? u : w);
    }
  } else {
    for (NodeId n : nb)
      if (unit(position(n) - p, &u)) out.push_back(u);
  }
  return out;
}

void PlaneBasis(const Vec3& n, Vec3* u, Vec3* v) {
  *u = n.unitOrthogonal();
  *v = n.cross(*u);
}

const SectionCurve* ClosestCurve(const std::vector<SectionCurve>& curves, const Vec3& p) {
  const SectionCurve* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const SectionCurve& c : curves) {
    double d = std::numeric_limits<double>::infinity();
    if (c.points.size() == 1) d = (p - c.points[0]).norm();
    ForEachSegment(
        c, [&](const Vec3& a, const Vec3& b) { d = std::min(d, SegmentDistance(p, a, b)); });
    if (d < best_d) {
      best_d = d;
      best = &c;
    }
  }
  return best;
}

std::vector<Vec3> VerticesAndMidpoints(const SectionCurve& curve) {
  std::vector<Vec3> out(curve.points.begin(), curve.points.end());
  ForEachSegment(curve, [&](const Vec3& a, const Vec3& b) { out.push_back(0.5 * (a + b)); });
  return out;
}

bool AreaCentroid(const SectionCurve& curve, const Vec3& n, Vec3* centroid, double* area) {
  if (!curve.closed || curve.points.size() < 3) return false;
  // Fan triangles from the first point; signed areas along n.
  const Vec3& o = curve.points[0];
  double total = 0;
  Vec3 moment = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < curve.points.size(); ++i) {
    const Vec3& a = curve.points[i];
    const Vec3& b = curve.points[i + 1];
    double t = 0.5 * (a - o).cross(b - o).dot(n);
    total += t;
    moment += t * (o + a + b) / 3.0;
  }
  if (!(std::abs(total) > 0)) return false;
  *centroid = moment / total;
  // Project on the plane through the curve's first point.
  *centroid -= (*centroid - o).dot(n) * n;
  *area = std::abs(total);
  return centroid->allFinite();
}

}  // namespace skeletonlab::ops::mesh_internal
