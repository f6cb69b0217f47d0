#include "skeletonlab/ops/check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include "ops/mesh_geometry.h"
#include "skeletonlab/algo/spurious.h"

namespace skeletonlab::ops {
namespace {

using CellKey = std::array<std::int64_t, 3>;
struct CellHash {
  std::size_t operator()(const CellKey& k) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k[1]) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k[2]) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};
using Grid = std::unordered_map<CellKey, std::vector<NodeId>, CellHash>;

CellKey CellOf(const Vec3& p, double h) {
  return {static_cast<std::int64_t>(std::floor(p.x() / h)),
          static_cast<std::int64_t>(std::floor(p.y() / h)),
          static_cast<std::int64_t>(std::floor(p.z() / h))};
}

// Leaves whose ball meets the ball of a node off the leaf's own branch.
std::vector<NodeId> IntersectingLeaves(const Skeleton& s, const std::vector<Branch>& branches) {
  // The nodes each leaf ignores: its branch, except a branching end.
  std::unordered_map<NodeId, const Branch*> branch_of_leaf;
  for (const Branch& b : branches) {
    if (b.kind != BranchKind::kLeafEnding) continue;
    for (NodeId end : {b.front(), b.back()})
      if (s.Degree(end) == 1) branch_of_leaf[end] = &b;
  }
  double radius_sum = 0, max_radius = 0;
  s.ForEachNode([&](const Node& n) {
    radius_sum += n.radius;
    max_radius = std::max(max_radius, n.radius);
  });
  std::vector<NodeId> out;
  if (branch_of_leaf.empty() || !(max_radius > 0)) return out;

  // Nodes with a radius up to h go into the cell of their centre; larger
  // ("big") ones are checked against every leaf directly.
  const double h = std::max(2 * radius_sum / s.NodeCount(), 1e-12 * max_radius);
  Grid grid;
  std::vector<NodeId> big;
  s.ForEachNode([&](const Node& n) {
    if (n.radius > h) {
      big.push_back(n.id);
    } else {
      grid[CellOf(n.position, h)].push_back(n.id);
    }
  });
  for (const auto& [leaf, branch] : branch_of_leaf) {
    const Node& l = s.Get(leaf);
    std::unordered_set<NodeId> own;
    for (NodeId id : branch->nodes)
      if (s.Degree(id) < 3) own.insert(id);
    auto meets = [&](NodeId id) {
      if (own.count(id)) return false;
      const Node& n = s.Get(id);
      return (n.position - l.position).norm() < l.radius + n.radius;
    };
    bool found = std::any_of(big.begin(), big.end(), meets);
    if (!found && l.radius > 0) {
      const std::int64_t k = static_cast<std::int64_t>(std::ceil((l.radius + h) / h));
      const double cells = std::pow(2.0 * k + 1, 3);
      if (cells > static_cast<double>(s.NodeCount())) {
        s.ForEachNode([&](const Node& n) { found = found || (n.radius <= h && meets(n.id)); });
      } else {
        CellKey c = CellOf(l.position, h);
        for (std::int64_t dx = -k; dx <= k && !found; ++dx)
          for (std::int64_t dy = -k; dy <= k && !found; ++dy)
            for (std::int64_t dz = -k; dz <= k && !found; ++dz) {
              auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
              if (it != grid.end())
                found = std::any_of(it->second.begin(), it->second.end(), meets);
            }
      }
    }
    if (found) out.push_back(leaf);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Nodes within `tolerance` (strictly closer; equal when 0) of a node with a
// smaller id.
std::vector<NodeId> Duplicates(const Skeleton& s, double tolerance) {
  std::vector<NodeId> out;
  std::vector<NodeId> ids = s.SortedIds();
  if (!(tolerance > 0)) {
    struct Hash {
      std::size_t operator()(const Vec3& p) const noexcept {
        std::hash<double> h;
        return h(p.x()) ^ (h(p.y()) * 31) ^ (h(p.z()) * 1009);
      }
    };
    std::unordered_set<Vec3, Hash> seen;
    for (NodeId id : ids)
      if (!seen.insert(s.Get(id).position).second) out.push_back(id);
    return out;
  }
  Grid grid;
  for (NodeId id : ids) {
    const Vec3& p = s.Get(id).position;
    CellKey c = CellOf(p, tolerance);
    bool dup = false;
    for (int dx = -1; dx <= 1 && !dup; ++dx)
      for (int dy = -1; dy <= 1 && !dup; ++dy)
        for (int dz = -1; dz <= 1 && !dup; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (NodeId other : it->second)
            if ((s.Get(other).position - p).norm() < tolerance) dup = true;
        }
    if (dup) out.push_back(id);
    grid[c].push_back(id);
  }
  return out;
}

// Somas: connected groups of type-1 nodes, each named by its node of largest
// radius (smallest id among equals); for a typed skeleton, the components
// with no soma or several, each named by its smallest id.
void CheckSomas(const Skeleton& s, const ComponentLabels& labels, CheckReport* r) {
  std::unordered_set<NodeId> seen;
  std::vector<std::size_t> somas_per_component(labels.count, 0);
  std::vector<NodeId> smallest(labels.count, NodeId{~std::uint64_t{0}});
  for (NodeId id : s.SortedIds()) {
    const Node& n = s.Get(id);
    if (n.type != kUndefinedType) r->typed = true;
    std::uint32_t c = labels.label.at(id);
    smallest[c] = std::min(smallest[c], id);
    if (n.type != kSomaType || !seen.insert(id).second) continue;
    NodeId best = id;
    std::vector<NodeId> stack{id};
    while (!stack.empty()) {
      NodeId x = stack.back();
      stack.pop_back();
      const Node& nx = s.Get(x);
      const Node& nb = s.Get(best);
      if (nx.radius > nb.radius || (nx.radius == nb.radius && x < best)) best = x;
      for (NodeId y : s.Neighbors(x))
        if (s.Get(y).type == kSomaType && seen.insert(y).second) stack.push_back(y);
    }
    r->somas.push_back(best);
    ++somas_per_component[c];
  }
  std::sort(r->somas.begin(), r->somas.end());
  if (!r->typed) return;
  for (std::size_t c = 0; c < labels.count; ++c) {
    if (somas_per_component[c] == 0) r->components_without_soma.push_back(smallest[c]);
    if (somas_per_component[c] > 1) r->components_with_several_somas.push_back(smallest[c]);
  }
  std::sort(r->components_without_soma.begin(), r->components_without_soma.end());
  std::sort(r->components_with_several_somas.begin(), r->components_with_several_somas.end());
}

// Whether `p`, in the plane of the closed `curve` with unit normal `n`, lies
// inside the curve's polygon (even-odd rule in the plane's basis).
bool AroundInPlane(const SectionCurve& curve, const Vec3& n, const Vec3& p) {
  Vec3 u, v;
  mesh_internal::PlaneBasis(n, &u, &v);
  const double px = p.dot(u), py = p.dot(v);
  bool inside = false;
  const std::size_t k = curve.points.size();
  for (std::size_t i = 0, j = k - 1; i < k; j = i++) {
    const double xi = curve.points[i].dot(u), yi = curve.points[i].dot(v);
    const double xj = curve.points[j].dot(u), yj = curve.points[j].dot(v);
    if ((yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

}  // namespace

StatusOr<CheckReport> Check(const Skeleton& s, const CheckParams& p,
                            const SurfaceQuery* surface_or_null) {
  if (!(p.spurious_scale >= 0) || !std::isfinite(p.spurious_scale))
    return Status::InvalidArgument("spurious_scale must be finite and >= 0")
        .WithReason("BAD_PARAMETER");
  if (!(p.duplicate_tolerance >= 0) || !std::isfinite(p.duplicate_tolerance))
    return Status::InvalidArgument("duplicate_tolerance must be finite and >= 0")
        .WithReason("BAD_PARAMETER");

  CheckReport r;
  r.nodes = s.NodeCount();
  r.links = s.LinkCount();
  r.kinds = CountKinds(s);
  std::vector<Branch> branches = Branches(s);
  for (const Branch& b : branches) {
    switch (b.kind) {
      case BranchKind::kLeafEnding:
        ++r.branches.leaf_ending;
        break;
      case BranchKind::kInternal:
        ++r.branches.internal;
        break;
      case BranchKind::kLooping:
        ++r.branches.looping;
        break;
      case BranchKind::kRing:
        ++r.branches.ring;
        break;
    }
    // The candidates of remove-spurious: internal branches, and leaf-ending
    // ones with a branching end (a chain between two leaves is a whole
    // component).
    const bool candidate =
        b.kind == BranchKind::kInternal || (b.kind == BranchKind::kLeafEnding &&
                                            (s.Degree(b.front()) >= 3 || s.Degree(b.back()) >= 3));
    if (candidate) {
      const Node& x = s.Get(b.front());
      const Node& y = s.Get(b.back());
      algo::BranchEnds ends{x.position, x.radius, y.position, y.radius, 0.0};
      if (algo::EndBallsIntersect(ends, p.spurious_scale))
        r.spurious_branches.push_back(b.Reference());
    }
  }
  std::sort(r.spurious_branches.begin(), r.spurious_branches.end());
  ComponentLabels labels = Components(s);
  r.components = labels.count;
  r.loops = r.links + r.components - r.nodes;
  s.ForEachLink(
      [&](Link l) { r.total_length += (s.Get(l.a).position - s.Get(l.b).position).norm(); });
  r.intersecting_leaves = IntersectingLeaves(s, branches);
  for (NodeId id : s.SortedIds()) {
    double radius = s.Get(id).radius;
    if (!std::isfinite(radius)) {
      r.non_finite_radius_nodes.push_back(id);
    } else if (radius == 0) {
      r.zero_radius_nodes.push_back(id);
    }
  }
  r.duplicate_nodes = Duplicates(s, p.duplicate_tolerance * BoundingBoxDiagonal(s));
  CheckSomas(s, labels, &r);

  if (surface_or_null == nullptr) return r;
  const SurfaceQuery& surface = *surface_or_null;
  r.has_mesh = true;
  r.mesh_closed = surface.IsClosed();
  std::vector<NodeId> ids = s.SortedIds();
  if (r.mesh_closed)
    for (NodeId id : ids)
      if (!surface.IsInside(s.Get(id).position)) r.outside_nodes.push_back(id);
  if (!ids.empty()) {
    double sum = 0;
    r.surface_distance_max = -1;
    for (NodeId id : ids) {
      double d = surface.Closest(s.Get(id).position).distance;
      sum += d;
      if (d > r.surface_distance_max) {
        r.surface_distance_max = d;
        r.farthest_from_surface = id;
      }
    }
    r.surface_distance_mean = sum / static_cast<double>(ids.size());
  }
  if (!p.centeredness) return r;

  mesh_internal::PositionOf position = [&s](NodeId n) -> const Vec3& { return s.Get(n).position; };
  double sum = 0, max = 0;
  for (NodeId id : ids) {
    std::size_t degree = s.Degree(id);
    if (degree != 1 && degree != 2) continue;
    std::vector<Vec3> normals = mesh_internal::PlaneNormals(s, id, position);
    if (normals.empty()) continue;
    const Vec3& at = s.Get(id).position;
    std::vector<SectionCurve> curves = surface.Section(at, normals[0]);
    const SectionCurve* c = mesh_internal::ClosestCurve(curves, at);
    Vec3 centroid;
    double area = 0;
    if (c == nullptr || !mesh_internal::AreaCentroid(*c, normals[0], &centroid, &area)) continue;
    // Only a section that closes around the node measures its centring: a
    // node outside the nearest closed curve (a sliver of a non-manifold mesh,
    // or a node outside the shape) has no section of its own.
    if (!AroundInPlane(*c, normals[0], at)) continue;
    double value = (at - centroid).norm() / std::sqrt(area / std::numbers::pi);
    sum += value;
    max = std::max(max, value);
    ++r.centeredness_nodes;
  }
  if (r.centeredness_nodes > 0) {
    r.centeredness = sum / r.centeredness_nodes;
    r.max_centeredness = max;
  }
  return r;
}

}  // namespace skeletonlab::ops
