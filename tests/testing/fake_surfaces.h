// Exact analytic surfaces behind the SurfaceQuery interface, for the tests of
// operations that use the document's mesh (move with keep inside, fix-external,
// recenter, estimate-radii, ...). Every answer is computed in closed form, so a
// test can state the expected result exactly.
//
//   SphereSurface    centre, radius.
//   CylinderSurface  the tube of a radius around the segment a-b, closed by two
//                    flat caps (capped, the default) or open at both ends (a
//                    surface that is not closed).
//
// Conventions: normals are unit and point out of the solid. On a cylinder's rim
// (the circles where the tube meets a cap) a closest point's normal is the
// direction from the rim towards the query point. Closest() of a point on the
// axis or at the sphere's centre picks a fixed perpendicular direction.
// Section() samples curved parts with about `section_points` points per full
// turn (default 64); every returned point lies on the surface, straight parts
// (cap chords, the sides of a section along the axis) are given by their ends.
// A plane that only touches the surface gives no curve. IsInside is strict.
// REQUIRES: radius > 0, a != b, section_points >= 8; IsInside only on a closed
// surface (an open cylinder reports a test failure and answers false).
#pragma once

#include <vector>

#include "skeletonlab/mesh/surface_query.h"

namespace skeletonlab::testing {

class SphereSurface : public SurfaceQuery {
 public:
  SphereSurface(const Vec3& center, double radius, int section_points = 64);

  bool IsClosed() const override { return true; }
  SurfacePoint Closest(const Vec3& p) const override;
  bool IsInside(const Vec3& p) const override;
  std::vector<RayHit> CastRay(const Vec3& origin, const Vec3& direction) const override;
  std::vector<SectionCurve> Section(const Vec3& point, const Vec3& normal) const override;
  Vec3 BoundsMin() const override;
  Vec3 BoundsMax() const override;

 private:
  Vec3 center_;
  double radius_;
  int section_points_;
};

class CylinderSurface : public SurfaceQuery {
 public:
  CylinderSurface(const Vec3& a, const Vec3& b, double radius, bool capped = true,
                  int section_points = 64);

  bool IsClosed() const override { return capped_; }
  SurfacePoint Closest(const Vec3& p) const override;
  bool IsInside(const Vec3& p) const override;
  std::vector<RayHit> CastRay(const Vec3& origin, const Vec3& direction) const override;
  std::vector<SectionCurve> Section(const Vec3& point, const Vec3& normal) const override;
  Vec3 BoundsMin() const override;
  Vec3 BoundsMax() const override;

 private:
  // Axial coordinate h of p (0 at a, length_ at b) and its radial unit vector.
  void Decompose(const Vec3& p, double* h, double* rho, Vec3* radial) const;

  Vec3 a_, b_, axis_;  // axis_ is the unit vector from a to b
  double length_;
  double radius_;
  bool capped_;
  int section_points_;
};

}  // namespace skeletonlab::testing
