#include "skeletonlab/ops/fix_external.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "skeletonlab/edit/edit_builder.h"
#include "skeletonlab/ops/common.h"

namespace skeletonlab::ops {
namespace {

// An inside position for the outside point p, or nullopt.
std::optional<Vec3> MoveInside(const Vec3& p, double epsilon, const SurfaceQuery& surface) {
  SurfacePoint c = surface.Closest(p);
  // The paper's move along the closest face's normal.
  Vec3 along_normal = p - (c.distance + epsilon) * c.normal;
  if (along_normal.allFinite() && surface.IsInside(along_normal)) return along_normal;
  if (!(c.distance > 0)) return std::nullopt;  // on the surface: no direction to go
  // Past the closest point, with a shrinking margin for thin parts.
  Vec3 towards = (c.point - p) / c.distance;
  double e = epsilon;
  for (int i = 0; i <= 10; ++i, e *= 0.5) {
    Vec3 q = c.point + e * towards;
    if (q.allFinite() && surface.IsInside(q)) return q;
  }
  // The middle of the first inside stretch along that direction.
  std::vector<RayHit> hits = surface.CastRay(p, towards);
  for (std::size_t i = 0; i + 1 < hits.size(); ++i) {
    if (hits[i].normal.dot(towards) < 0 && hits[i + 1].normal.dot(towards) > 0) {
      Vec3 q = p + 0.5 * (hits[i].t + hits[i + 1].t) * towards;
      if (surface.IsInside(q)) return q;
    }
  }
  return std::nullopt;
}

}  // namespace

StatusOr<OpResult> FixExternal(const Skeleton& s, const FixExternalParams& p,
                               const SurfaceQuery& surface) {
  if (!surface.IsClosed())
    return Status::FailedPrecondition(
               "fix-external needs a closed mesh, and the document's mesh is not closed")
        .WithReason("MESH_NOT_CLOSED");
  double epsilon = 1e-3 * (surface.BoundsMax() - surface.BoundsMin()).norm();
  if (p.epsilon) {
    if (!std::isfinite(*p.epsilon) || !(*p.epsilon > 0))
      return Status::InvalidArgument("epsilon must be finite and positive")
          .WithReason("BAD_PARAMETER");
    epsilon = *p.epsilon;
  }

  EditBuilder b(s);
  std::vector<NodeId> moved, stuck;
  double max_shift = 0;
  std::vector<NodeId> kept;
  for (NodeId id : s.SortedIds()) {
    const Vec3& position = s.Get(id).position;
    if (surface.IsInside(position)) continue;
    if (IsProtected(s.Get(id), p.protect)) {  // stays outside, reported
      kept.push_back(id);
      continue;
    }
    std::optional<Vec3> inside = MoveInside(position, epsilon, surface);
    if (!inside) {
      stuck.push_back(id);
      continue;
    }
    b.SetPosition(id, *inside);
    moved.push_back(id);
    max_shift = std::max(max_shift, (*inside - position).norm());
  }
  if (!stuck.empty())
    return Status::FailedPrecondition(std::string(stuck.size() == 1 ? "node " : "nodes ") +
                                      JoinIds(stuck) + " could not be moved inside the mesh")
        .WithReason("CANNOT_MOVE_INSIDE")
        .WithNodes(stuck);

  OpResult out;
  out.edit = b.Finish();
  out.report.summary = moved.empty()
                           ? "no node was outside the mesh"
                           : "moved " + std::to_string(moved.size()) +
                                 (moved.size() == 1 ? " node" : " nodes") + " inside the mesh";
  out.report.nodes = moved;
  out.report.kept = std::move(kept);
  out.report.values = {
      {"moved", static_cast<double>(moved.size())}, {"max_shift", max_shift}, {"epsilon", epsilon}};
  return out;
}

}  // namespace skeletonlab::ops
