#include "skeletonlab/ops/recenter.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "ops/mesh_geometry.h"
#include "skeletonlab/algo/ellipse_fit.h"
#include "skeletonlab/algo/sqem.h"
#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/graph/topology.h"
#include "skeletonlab/ops/common.h"
#include "skeletonlab/interrupt.h"
#include "skeletonlab/progress.h"

namespace skeletonlab::ops {
namespace {

using mesh_internal::ClosestCurve;
using mesh_internal::PlaneBasis;
using mesh_internal::PlaneNormals;
using mesh_internal::VerticesAndMidpoints;

struct Answer {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
};

Status CheckParams(const RecenterParams& p) {
  auto bad = [](std::string what) {
    return Status::InvalidArgument(std::move(what)).WithReason("BAD_PARAMETER");
  };
  if (p.method == RecenterMethod::kIterative) {
    if (p.rays < 2 || p.rays % 2 != 0) return bad("rays must be even and at least 2");
    if (p.iterations < 0) return bad("iterations must be 0 (until converged) or more");
    if (!(p.convergence > 0) || !std::isfinite(p.convergence))
      return bad("convergence must be finite and positive");
    if (p.max_passes < 1) return bad("max_passes must be at least 1");
  }
  if (p.method == RecenterMethod::kSqem &&
      (!(p.z_score_limit > 0) || !std::isfinite(p.z_score_limit)))
    return bad("z_score_limit must be finite and positive");
  return Status::Ok();
}

class Recenterer {
 public:
  Recenterer(const Skeleton& s, const RecenterParams& p, const SurfaceQuery& surface)
      : s_(s), p_(p), surface_(surface) {}

  const Vec3& PositionOf(NodeId id) const {
    auto it = position_.find(id);
    return it == position_.end() ? s_.Get(id).position : it->second;
  }
  double RadiusOf(NodeId id) const {
    auto it = radius_.find(id);
    return it == radius_.end() ? s_.Get(id).radius : it->second;
  }
  void Set(NodeId id, const Vec3& position, std::optional<double> radius) {
    position_[id] = position;
    if (radius) radius_[id] = *radius;
  }
  const std::unordered_map<NodeId, Vec3>& positions() const { return position_; }
  const std::unordered_map<NodeId, double>& radii() const { return radius_; }

  // The method's answer for node `id` at the current positions.
  std::optional<Answer> Solve(NodeId id) const {
    mesh_internal::PositionOf position = [this](NodeId n) -> const Vec3& { return PositionOf(n); };
    std::vector<Vec3> normals = PlaneNormals(s_, id, position);
    if (normals.empty()) return std::nullopt;
    const Vec3& origin = PositionOf(id);
    std::optional<Answer> answer;
    if (p_.method == RecenterMethod::kSqem) {
      answer = Sqem(origin, normals, s_.Degree(id) >= 3);
    } else {
      Vec3 sum = Vec3::Zero();
      double radius_sum = 0;
      int found = 0;
      for (const Vec3& n : normals) {
        std::optional<Answer> a = OnPlane(origin, n);
        if (!a) continue;
        sum += a->centre;
        radius_sum += a->radius;
        ++found;
      }
      if (found == 0) return std::nullopt;
      answer = Answer{sum / found, radius_sum / found};
      if (p_.method != RecenterMethod::kIterative)
        answer->radius = surface_.Closest(answer->centre).distance;
    }
    if (!answer || !answer->centre.allFinite() || !std::isfinite(answer->radius) ||
        answer->radius < 0)
      return std::nullopt;
    if (surface_.IsClosed() && !surface_.IsInside(answer->centre)) return std::nullopt;
    return answer;
  }

 private:
  std::optional<Answer> OnPlane(const Vec3& origin, const Vec3& n) const {
    switch (p_.method) {
      case RecenterMethod::kIterative:
        return Iterative(origin, n);
      case RecenterMethod::kEllipseFit:
        return Ellipse(origin, n);
      case RecenterMethod::kCuttingPlane:
        return CuttingPlane(origin, n);
      case RecenterMethod::kSqem:
        break;
    }
    return std::nullopt;
  }

  // The nearest hit where the ray leaves the solid.
  std::optional<Vec3> Exit(const Vec3& origin, const Vec3& d) const {
    for (const RayHit& h : surface_.CastRay(origin, d))
      if (h.normal.dot(d) > 0) return h.point;
    return std::nullopt;
  }

  std::optional<Answer> Iterative(const Vec3& origin, const Vec3& n) const {
    Vec3 u, v;
    PlaneBasis(n, &u, &v);
    const int pairs = p_.rays / 2;
    Vec3 centre = Vec3::Zero();
    double half = 0;
    int found = 0;
    for (int k = 0; k < pairs; ++k) {
      double theta = std::numbers::pi * k / pairs;
      Vec3 d = std::cos(theta) * u + std::sin(theta) * v;
      std::optional<Vec3> a = Exit(origin, d);
      if (!a) continue;
      std::optional<Vec3> b = Exit(origin, -d);
      if (!b) continue;
      centre += 0.5 * (*a + *b);
      half += 0.5 * (*a - *b).norm();
      ++found;
    }
    if (found == 0) return std::nullopt;
    return Answer{centre / found, half / found};
  }

  std::optional<SectionCurve> NearestSection(const Vec3& origin, const Vec3& n) const {
    std::vector<SectionCurve> curves = surface_.Section(origin, n);
    const SectionCurve* c = ClosestCurve(curves, origin);
    if (c == nullptr || c->points.size() < 2) return std::nullopt;
    return *c;
  }

  std::optional<Answer> Ellipse(const Vec3& origin, const Vec3& n) const {
    std::optional<SectionCurve> curve = NearestSection(origin, n);
    if (!curve) return std::nullopt;
    Vec3 u, v;
    PlaneBasis(n, &u, &v);
    std::vector<Eigen::Vector2d> points;
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const Vec3& q : VerticesAndMidpoints(*curve)) {
      Eigen::Vector2d r((q - origin).dot(u), (q - origin).dot(v));
      points.push_back(r);
      lo = lo.cwiseMin(r);
      hi = hi.cwiseMax(r);
    }
    std::optional<algo::Ellipse2> e = algo::FitEllipse(points);
    if (!e) return std::nullopt;
    // A centre beyond the points it was fitted to is no answer.
    Eigen::Vector2d margin = 0.05 * (hi - lo);
    if ((e->center.array() < (lo - margin).array()).any() ||
        (e->center.array() > (hi + margin).array()).any())
      return std::nullopt;
    return Answer{origin + e->center.x() * u + e->center.y() * v, 0};
  }

  std::optional<Answer> CuttingPlane(const Vec3& origin, const Vec3& n) const {
    std::optional<SectionCurve> curve = NearestSection(origin, n);
    if (!curve) return std::nullopt;
    // Midpoints weighted by their segment's length, so that the result does
    // not depend on where the mesh's edges happen to cross the plane.
    const std::vector<Vec3>& pts = curve->points;
    Vec3 sum = Vec3::Zero();
    double total = 0;
    const std::size_t segments = curve->closed ? pts.size() : pts.size() - 1;
    for (std::size_t i = 0; i < segments; ++i) {
      const Vec3& a = pts[i];
      const Vec3& b = pts[(i + 1) % pts.size()];
      double length = (b - a).norm();
      sum += length * 0.5 * (a + b);
      total += length;
    }
    if (!(total > 0)) return std::nullopt;
    return Answer{sum / total, 0};
  }

  // Tangent planes of the surface at the z-score-filtered section points:
  // the faces' normals when the section carries them, else the closest
  // surface point's.
  void SqemPlanes(const Vec3& origin, const Vec3& n, std::vector<algo::OrientedPlane>* out) const {
    std::optional<SectionCurve> curve = NearestSection(origin, n);
    if (!curve) return;
    const std::vector<Vec3>& v = curve->points;
    const std::size_t segments = curve->closed ? v.size() : v.size() - 1;
    std::vector<algo::OrientedPlane> planes;  // vertices, then segment midpoints
    std::vector<double> distances;            // of those points to the node
    if (curve->normals.size() == segments) {
      const std::vector<Vec3>& sn = curve->normals;
      for (std::size_t i = 0; i < v.size(); ++i) {
        Vec3 normal = Vec3::Zero();
        if (i < segments) normal += sn[i];
        if (i > 0 || curve->closed) normal += sn[(i + segments - 1) % segments];
        planes.push_back({v[i], normal.normalized()});
      }
      for (std::size_t i = 0; i < segments; ++i)
        planes.push_back({0.5 * (v[i] + v[(i + 1) % v.size()]), sn[i]});
      for (const algo::OrientedPlane& pl : planes) distances.push_back((pl.point - origin).norm());
    } else {
      for (const Vec3& q : VerticesAndMidpoints(*curve)) {
        SurfacePoint c = surface_.Closest(q);
        planes.push_back({c.point, c.normal});
        distances.push_back((q - origin).norm());
      }
    }
    for (std::size_t i : algo::ZScoreInliers(distances, p_.z_score_limit))
      if (planes[i].normal.allFinite() && planes[i].normal.squaredNorm() > 0.5)
        out->push_back(planes[i]);
  }

  std::optional<Answer> Sqem(const Vec3& origin, const std::vector<Vec3>& normals,
                             bool branching) const {
    std::vector<algo::OrientedPlane> planes;
    for (const Vec3& n : normals) SqemPlanes(origin, n, &planes);
    std::vector<Vec3> directions;
    if (branching) {
      directions = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    } else {
      Vec3 u, v;
      PlaneBasis(normals[0], &u, &v);
      directions = {u, v};
    }
    std::optional<algo::Sphere> sphere = algo::FitSphereToPlanes(planes, origin, directions);
    if (!sphere) return std::nullopt;
    return Answer{sphere->center, sphere->radius};
  }

  const Skeleton& s_;
  const RecenterParams& p_;
  const SurfaceQuery& surface_;
  std::unordered_map<NodeId, Vec3> position_;
  std::unordered_map<NodeId, double> radius_;
};

// The branching zones (see the header) on every branch that holds a node of
// `selected`; each branch is walked once. Returns the protected nodes and the
// branches walked.
void FindZones(const Skeleton& s, const std::vector<NodeId>& selected,
               std::unordered_set<NodeId>* protected_nodes, std::vector<Branch>* branches) {
  std::unordered_set<NodeId> seen;  // interior nodes of walked branches
  std::unordered_set<Link, LinkHash> seen_links;
  auto walk_branch = [&](NodeId a, NodeId b) {
    if (seen_links.count(MakeLink(a, b))) return;
    StatusOr<Branch> branch = BranchOf(s, a, b);
    if (!branch.ok()) return;
    const std::vector<NodeId>& v = branch->nodes;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) seen_links.insert(MakeLink(v[i], v[i + 1]));
    for (NodeId id : branch->Interior()) seen.insert(id);
    if (branch->kind == BranchKind::kRing) return;
    auto zone_from = [&](std::size_t end, int step) {
      NodeId centre = v[end];
      if (s.Degree(centre) < 3) return;
      const Node& c = s.Get(centre);
      if (!(c.radius > 0)) return;
      protected_nodes->insert(centre);
      for (std::size_t k = end + step; k < v.size(); k += step) {
        if ((s.Get(v[k]).position - c.position).norm() >= c.radius) break;
        protected_nodes->insert(v[k]);
        if (k == 0) break;
      }
    };
    zone_from(0, 1);
    zone_from(v.size() - 1, -1);
    branches->push_back(std::move(*branch));
  };
  for (NodeId id : selected) {
    if (seen.count(id)) continue;
    std::span<const NodeId> nb = s.Neighbors(id);
    if (nb.size() == 2) {
      walk_branch(id, nb[0]);
    } else {
      for (NodeId n : nb) walk_branch(id, n);  // every branch at an end
    }
  }
}

}  // namespace

StatusOr<OpResult> Recenter(const Skeleton& s, const RecenterParams& p,
                            const SurfaceQuery& surface) {
  SKL_RETURN_IF_ERROR(CheckParams(p));
  std::vector<NodeId> selected = p.nodes;
  if (selected.empty()) {
    selected = s.SortedIds();
  } else {
    SKL_RETURN_IF_ERROR(RequireDistinctNonEmpty(selected, "nodes"));
    SKL_RETURN_IF_ERROR(RequireNodes(s, selected));
  }
  // Protected nodes (locked, protected types) stay where they are; as
  // unselected nodes they anchor the interpolation of branching zones.
  std::vector<NodeId> kept_nodes;
  std::erase_if(selected, [&](NodeId id) {
    if (!IsProtected(s.Get(id), p.protect)) return false;
    kept_nodes.push_back(id);
    return true;
  });
  std::unordered_set<NodeId> is_selected(selected.begin(), selected.end());

  std::unordered_set<NodeId> protected_nodes;
  std::vector<Branch> branches;
  if (p.protect_branching_zones) FindZones(s, selected, &protected_nodes, &branches);

  Recenterer work(s, p, surface);
  std::unordered_set<NodeId> no_answer;
  const bool iterative = p.method == RecenterMethod::kIterative;
  const bool until_converged = iterative && p.iterations == 0;
  const int passes = !iterative ? 1 : until_converged ? p.max_passes : p.iterations;
  int passes_made = 0;
  bool converged = !until_converged;
  for (int pass = 0; pass < passes && !(until_converged && converged); ++pass) {
    ++passes_made;
    // Step 1: every selected, unprotected node that still has answers, from
    // the positions of the previous pass (all at once).
    std::vector<std::pair<NodeId, Answer>> answers;
    for (std::size_t i = 0; i < selected.size(); ++i) {
      const NodeId id = selected[i];
      // Each node costs ray casts or plane sections: poll for cancellation
      // at every one, and report progress every 64 nodes. A pass of a fixed
      // count is 1 / passes of the way; converging passes each cover half of
      // what is left, so the figure moves and never goes back.
      PollInterruptNow();
      if (i % 64 == 0 && ProgressWanted()) {
        const double within = static_cast<double>(i) / static_cast<double>(selected.size());
        const double done =
            until_converged
                ? 1.0 - std::pow(0.5, pass) * (1.0 - 0.5 * within)
                : (static_cast<double>(pass) + within) / static_cast<double>(passes);
        ReportProgress(done, "pass " + std::to_string(pass + 1) + ", node " +
                                 std::to_string(i) + " of " + std::to_string(selected.size()));
      }
      if (protected_nodes.count(id) || no_answer.count(id)) continue;
      std::optional<Answer> a = work.Solve(id);
      if (a) {
        answers.emplace_back(id, *a);
      } else {
        no_answer.insert(id);
      }
    }
    // The mean shift of this pass, relative to each node's radius. (Not the
    // largest: where nodes are dense and noisy, a few next to nodes without
    // an answer keep sliding along the tube while the rest have settled.)
    double shifts = 0;
    for (const auto& [id, a] : answers) {
      double radius = std::max({a.radius, work.RadiusOf(id), 1e-12});
      shifts += (a.centre - work.PositionOf(id)).norm() / radius;
    }
    converged = answers.empty() || shifts / static_cast<double>(answers.size()) < p.convergence;
    for (const auto& [id, a] : answers)
      work.Set(id, a.centre, p.update_radii ? std::optional<double>(a.radius) : std::nullopt);

    // Step 2: protected nodes inside a branch, by arc length between the
    // nearest anchors (unprotected or unselected nodes, or the branch ends).
    for (const Branch& b : branches) {
      const std::vector<NodeId>& v = b.nodes;
      std::vector<double> arc(v.size(), 0.0);
      for (std::size_t i = 1; i < v.size(); ++i)
        arc[i] = arc[i - 1] + (s.Get(v[i]).position - s.Get(v[i - 1]).position).norm();
      auto floating = [&](std::size_t i) {
        return i > 0 && i + 1 < v.size() && protected_nodes.count(v[i]) && is_selected.count(v[i]);
      };
      for (std::size_t i = 1; i + 1 < v.size(); ++i) {
        if (!floating(i)) continue;
        std::size_t j = i;
        while (floating(j + 1)) ++j;
        std::size_t left = i - 1, right = j + 1;
        const Vec3 pl = work.PositionOf(v[left]), pr = work.PositionOf(v[right]);
        const double rl = work.RadiusOf(v[left]), rr = work.RadiusOf(v[right]);
        double span = arc[right] - arc[left];
        for (std::size_t k = i; k <= j; ++k) {
          double t = span > 0 ? (arc[k] - arc[left]) / span
                              : static_cast<double>(k - left) / static_cast<double>(right - left);
          work.Set(v[k], (1 - t) * pl + t * pr,
                   p.update_radii ? std::optional<double>((1 - t) * rl + t * rr) : std::nullopt);
        }
        i = j;
      }
    }
  }

  EditBuilder b(s);
  double max_shift = 0, shift_sum = 0;
  std::size_t recentred = 0;
  for (NodeId id : selected) {
    auto pos = work.positions().find(id);
    if (pos == work.positions().end()) continue;
    double shift = (pos->second - s.Get(id).position).norm();
    max_shift = std::max(max_shift, shift);
    shift_sum += shift;
    ++recentred;
    b.SetPosition(id, pos->second);
    auto r = work.radii().find(id);
    if (r != work.radii().end()) b.SetRadius(id, r->second);
  }
  std::vector<NodeId> failed(no_answer.begin(), no_answer.end());
  std::sort(failed.begin(), failed.end());
  std::size_t protected_selected = 0;
  for (NodeId id : selected) protected_selected += protected_nodes.count(id);

  OpResult out;
  out.edit = b.Finish();
  out.report.kept = std::move(kept_nodes);
  out.report.summary =
      "recentred " + std::to_string(recentred) + (recentred == 1 ? " node" : " nodes");
  if (iterative)
    out.report.summary += " in " + std::to_string(passes_made) +
                          (passes_made == 1 ? " pass" : " passes") +
                          (converged ? "" : " (not converged: raise max_passes)");
  if (!failed.empty())
    out.report.summary += "; no answer for " + std::to_string(failed.size()) +
                          (failed.size() == 1 ? " node" : " nodes");
  out.report.nodes = std::move(failed);
  out.report.values = {{"recentred", static_cast<double>(recentred)},
                       {"no_answer", static_cast<double>(out.report.nodes.size())},
                       {"protected", static_cast<double>(protected_selected)},
                       {"mean_shift", recentred ? shift_sum / recentred : 0.0},
                       {"max_shift", max_shift},
                       {"passes", static_cast<double>(passes_made)}};
  return out;
}

}  // namespace skeletonlab::ops
