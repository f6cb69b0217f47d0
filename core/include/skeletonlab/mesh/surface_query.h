// SurfaceQuery: what mesh-based operations ask of a triangle mesh.
//
// The interface keeps CGAL out of every header: core/cgal implements it on an
// AABB tree (built once per mesh and shared), and tests implement it with exact
// analytic surfaces (a cylinder, a sphere). Implementations are immutable after
// construction and safe to query from several threads at once.
#pragma once

#include <cstdint>
#include <vector>

#include "skeletonlab/graph/skeleton.h"

namespace skeletonlab {

struct SurfacePoint {
  Vec3 point = Vec3::Zero();   // the closest point on the surface
  Vec3 normal = Vec3::Zero();  // unit outward normal of its face
  std::int64_t face = -1;      // face index (-1 for analytic surfaces)
  double distance = 0;         // |query - point|, model units
};

struct RayHit {
  double t = 0;  // distance along the unit direction, > 0
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // unit outward normal at the hit
  std::int64_t face = -1;
};

// One connected piece of a plane section: a polyline of points on the surface.
struct SectionCurve {
  std::vector<Vec3> points;
  bool closed = false;  // the last point joins the first
  // Optional: the surface's outward unit normal along each segment (points[i]
  // to points[i + 1], then the closing segment), so points.size() - 1 entries
  // for an open curve and points.size() for a closed one; empty when the
  // implementation does not provide them (then ask Closest()).
  std::vector<Vec3> normals;
};

class SurfaceQuery {
 public:
  virtual ~SurfaceQuery() = default;

  // Whether the surface is closed (watertight), so that IsInside has meaning.
  virtual bool IsClosed() const = 0;
  // The closest surface point to p.
  virtual SurfacePoint Closest(const Vec3& p) const = 0;
  // Whether p is strictly inside the closed surface. REQUIRES: IsClosed().
  virtual bool IsInside(const Vec3& p) const = 0;
  // Every hit of the ray origin + t * direction, t > 0, sorted by t.
  // REQUIRES: direction has unit length.
  virtual std::vector<RayHit> CastRay(const Vec3& origin, const Vec3& direction) const = 0;
  // The section of the surface by the plane through `point` with unit `normal`,
  // as connected polylines.
  virtual std::vector<SectionCurve> Section(const Vec3& point, const Vec3& normal) const = 0;
  // Axis-aligned bounds of the surface.
  virtual Vec3 BoundsMin() const = 0;
  virtual Vec3 BoundsMax() const = 0;
};

}  // namespace skeletonlab
