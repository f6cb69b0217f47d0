#include "client/desktop/tools/picking.h"

#include <cmath>
#include <unordered_set>

namespace skeletonlab::desktop {

namespace {

// Projects every live slot once: screen x, y and depth (depth <= 0: behind).
struct Projected {
  std::vector<float> x, y, depth;
};

Projected ProjectAll(const DocumentMirror& mirror, const Camera& camera) {
  const QMatrix4x4 vp = camera.ViewProjection();
  const float* m = vp.constData();  // column-major
  const auto& rec = mirror.records();
  const double w = camera.viewport().width(), h = camera.viewport().height();
  Projected p;
  p.x.resize(rec.size());
  p.y.resize(rec.size());
  p.depth.resize(rec.size(), -1);
  for (std::size_t s = 0; s < rec.size(); ++s) {
    const NodeRecord& r = rec[s];
    if (r.kind < 0) continue;
    float cx = m[0] * r.x + m[4] * r.y + m[8] * r.z + m[12];
    float cy = m[1] * r.x + m[5] * r.y + m[9] * r.z + m[13];
    float cw = m[3] * r.x + m[7] * r.y + m[11] * r.z + m[15];
    if (cw <= 1e-9f) continue;
    p.x[s] = float((cx / cw + 1) * 0.5 * w);
    p.y[s] = float((1 - cy / cw) * 0.5 * h);
    p.depth[s] = cw;
  }
  return p;
}

double SegmentDistance(QPointF p, QPointF a, QPointF b, double* t_out) {
  QPointF ab = b - a, ap = p - a;
  double len2 = ab.x() * ab.x() + ab.y() * ab.y();
  double t = len2 > 0 ? (ap.x() * ab.x() + ap.y() * ab.y()) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  QPointF c = a + ab * t;
  if (t_out) *t_out = t;
  return std::hypot(p.x() - c.x(), p.y() - c.y());
}

}  // namespace

std::optional<std::uint64_t> PickNode(const DocumentMirror& mirror, const Camera& camera,
                                      QPointF screen, double tolerance) {
  Projected p = ProjectAll(mirror, camera);
  std::optional<std::uint64_t> best;
  double best_d = tolerance, best_depth = 0;
  for (std::size_t s = 0; s < p.x.size(); ++s) {
    if (p.depth[s] <= 0) continue;
    double d = std::hypot(p.x[s] - screen.x(), p.y[s] - screen.y());
    if (d > tolerance) continue;
    // Within a pixel of the best, the nearer to the eye wins.
    bool better = !best || d < best_d - 1.0 || (d < best_d + 1.0 && p.depth[s] < best_depth);
    if (better) {
      best = mirror.slot_ids()[s];
      best_d = std::min(d, best_d);
      best_depth = p.depth[s];
    }
  }
  return best;
}

std::optional<LinkPair> PickLink(const DocumentMirror& mirror, const Camera& camera, QPointF screen,
                                 double tolerance) {
  Projected p = ProjectAll(mirror, camera);
  std::optional<LinkPair> best;
  double best_d = tolerance, best_depth = 0;
  const auto& ls = mirror.link_slots();
  for (std::size_t i = 0; i < ls.size(); ++i) {
    std::uint32_t a = ls[i][0], b = ls[i][1];
    if (p.depth[a] <= 0 || p.depth[b] <= 0) continue;
    double t;
    double d = SegmentDistance(screen, QPointF(p.x[a], p.y[a]), QPointF(p.x[b], p.y[b]), &t);
    if (d > tolerance) continue;
    double depth = p.depth[a] + (p.depth[b] - p.depth[a]) * t;
    bool better = !best || d < best_d - 1.0 || (d < best_d + 1.0 && depth < best_depth);
    if (better) {
      best = mirror.link_ids()[i];
      best_d = std::min(d, best_d);
      best_depth = depth;
    }
  }
  return best;
}

std::vector<std::uint64_t> NodesInRect(const DocumentMirror& mirror, const Camera& camera,
                                       const QRectF& rect) {
  Projected p = ProjectAll(mirror, camera);
  std::vector<std::uint64_t> out;
  QRectF r = rect.normalized();
  for (std::size_t s = 0; s < p.x.size(); ++s) {
    if (p.depth[s] <= 0) continue;
    if (r.contains(QPointF(p.x[s], p.y[s]))) out.push_back(mirror.slot_ids()[s]);
  }
  return out;
}

std::vector<LinkPair> BranchesInRect(const DocumentMirror& mirror, const Camera& camera,
                                     const QRectF& rect) {
  Projected p = ProjectAll(mirror, camera);
  QRectF r = rect.normalized();
  std::vector<LinkPair> out;
  std::unordered_set<LinkPair, LinkPairHash> covered;
  const auto& ls = mirror.link_slots();
  for (std::size_t i = 0; i < ls.size(); ++i) {
    std::uint32_t a = ls[i][0], b = ls[i][1];
    if (p.depth[a] <= 0 || p.depth[b] <= 0) continue;
    if (!r.contains(QPointF(p.x[a], p.y[a])) || !r.contains(QPointF(p.x[b], p.y[b]))) continue;
    const LinkPair& l = mirror.link_ids()[i];
    if (covered.count(l)) continue;
    auto branch = mirror.Branch(l);
    if (!branch) continue;
    for (const LinkPair& bl : branch->links) covered.insert(bl);
    out.push_back(l);
  }
  return out;
}

}  // namespace skeletonlab::desktop
