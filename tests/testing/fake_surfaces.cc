#include "testing/fake_surfaces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace skeletonlab::testing {

namespace {

// Points of the curve X(phi) = centre + A cos(phi) e1 + B sin(phi) e2 for phi in
// [from, to], ends included, with about `per_turn` points per full turn.
std::vector<Vec3> Arc(const Vec3& centre, const Vec3& e1, const Vec3& e2, double semi_a,
                      double semi_b, double from, double to, int per_turn) {
  int segments =
      std::max(1, static_cast<int>(std::ceil(per_turn * (to - from) / (2 * M_PI) - 1e-9)));
  std::vector<Vec3> out;
  out.reserve(segments + 1);
  for (int i = 0; i <= segments; ++i) {
    double phi = i == segments ? to : from + (to - from) * i / segments;
    out.push_back(centre + semi_a * std::cos(phi) * e1 + semi_b * std::sin(phi) * e2);
  }
  return out;
}

// Appends `pts` to `out`, dropping a first point equal (within `tol`) to the last
// one already there.
void Append(std::vector<Vec3>* out, const std::vector<Vec3>& pts, double tol) {
  for (const Vec3& p : pts)
    if (out->empty() || (out->back() - p).norm() > tol) out->push_back(p);
}

SectionCurve Closed(std::vector<Vec3> pts, double tol) {
  if (pts.size() > 1 && (pts.front() - pts.back()).norm() <= tol) pts.pop_back();
  return {std::move(pts), true};
}

}  // namespace

// ---------------------------------------------------------------- sphere ----

SphereSurface::SphereSurface(const Vec3& center, double radius, int section_points)
    : center_(center), radius_(radius), section_points_(section_points) {
  SKL_CHECK(radius > 0 && center.allFinite() && section_points >= 8);
}

SurfacePoint SphereSurface::Closest(const Vec3& p) const {
  Vec3 d = p - center_;
  double n = d.norm();
  Vec3 dir = n > 0 ? Vec3(d / n) : Vec3::UnitX();
  SurfacePoint out;
  out.point = center_ + radius_ * dir;
  out.normal = dir;
  out.distance = std::abs(n - radius_);
  return out;
}

bool SphereSurface::IsInside(const Vec3& p) const {
  return (p - center_).squaredNorm() < radius_ * radius_;
}

std::vector<RayHit> SphereSurface::CastRay(const Vec3& origin, const Vec3& direction) const {
  Vec3 w = origin - center_;
  double b = w.dot(direction);
  double c = w.squaredNorm() - radius_ * radius_;
  double disc = b * b - c;
  std::vector<RayHit> hits;
  if (disc < 0) return hits;
  double root = std::sqrt(disc);
  std::vector<double> ts{-b - root};
  if (root > 0) ts.push_back(-b + root);
  for (double t : ts) {
    if (!(t > 0)) continue;
    RayHit h;
    h.t = t;
    h.point = origin + t * direction;
    h.normal = (h.point - center_) / radius_;
    hits.push_back(h);
  }
  return hits;
}

std::vector<SectionCurve> SphereSurface::Section(const Vec3& point, const Vec3& normal) const {
  Vec3 n = normal.normalized();
  double d = (center_ - point).dot(n);
  if (std::abs(d) >= radius_) return {};
  Vec3 c = center_ - d * n;
  double r = std::sqrt(radius_ * radius_ - d * d);
  Vec3 e1 = n.unitOrthogonal();
  Vec3 e2 = n.cross(e1);
  double tol = 1e-12 * radius_;
  return {Closed(Arc(c, e1, e2, r, r, 0, 2 * M_PI, section_points_), tol)};
}

Vec3 SphereSurface::BoundsMin() const { return center_ - Vec3::Constant(radius_); }
Vec3 SphereSurface::BoundsMax() const { return center_ + Vec3::Constant(radius_); }

// -------------------------------------------------------------- cylinder ----

CylinderSurface::CylinderSurface(const Vec3& a, const Vec3& b, double radius, bool capped,
                                 int section_points)
    : a_(a),
      b_(b),
      axis_((b - a).normalized()),
      length_((b - a).norm()),
      radius_(radius),
      capped_(capped),
      section_points_(section_points) {
  SKL_CHECK(radius > 0 && length_ > 0 && a.allFinite() && b.allFinite() && section_points >= 8);
}

void CylinderSurface::Decompose(const Vec3& p, double* h, double* rho, Vec3* radial) const {
  Vec3 w = p - a_;
  *h = w.dot(axis_);
  Vec3 v = w - *h * axis_;
  *rho = v.norm();
  *radial = *rho > 0 ? Vec3(v / *rho) : axis_.unitOrthogonal();
}

SurfacePoint CylinderSurface::Closest(const Vec3& p) const {
  double h, rho;
  Vec3 e;
  Decompose(p, &h, &rho, &e);
  SurfacePoint out;
  if (!capped_) {
    double hc = std::clamp(h, 0.0, length_);
    out.point = a_ + hc * axis_ + radius_ * e;
    out.normal = e;
    out.distance = (p - out.point).norm();
    return out;
  }
  if (h >= 0 && h <= length_ && rho <= radius_) {  // inside or on the surface
    double lateral = radius_ - rho, bottom = h, top = length_ - h;
    if (lateral <= bottom && lateral <= top) {
      out.point = a_ + h * axis_ + radius_ * e;
      out.normal = e;
      out.distance = lateral;
    } else if (bottom <= top) {
      out.point = p - h * axis_;
      out.normal = -axis_;
      out.distance = bottom;
    } else {
      out.point = p + top * axis_;
      out.normal = axis_;
      out.distance = top;
    }
    return out;
  }
  double hc = std::clamp(h, 0.0, length_);
  double rc = std::min(rho, radius_);
  out.point = a_ + hc * axis_ + rc * e;
  out.distance = (p - out.point).norm();
  if (h >= 0 && h <= length_) {
    out.normal = e;
  } else if (rho <= radius_) {
    out.normal = h < 0 ? Vec3(-axis_) : axis_;
  } else {
    out.normal = (p - out.point) / out.distance;  // on the rim
  }
  return out;
}

bool CylinderSurface::IsInside(const Vec3& p) const {
  if (!capped_) {
    ADD_FAILURE() << "IsInside called on an open cylinder (IsClosed() is false)";
    return false;
  }
  double h, rho;
  Vec3 e;
  Decompose(p, &h, &rho, &e);
  return h > 0 && h < length_ && rho < radius_;
}

std::vector<RayHit> CylinderSurface::CastRay(const Vec3& origin, const Vec3& direction) const {
  std::vector<RayHit> hits;
  Vec3 w = origin - a_;
  double h0 = w.dot(axis_), dh = direction.dot(axis_);
  Vec3 wp = w - h0 * axis_, dp = direction - dh * axis_;
  // Tube: |wp + t dp| = radius, with the axial coordinate within [0, length].
  double qa = dp.squaredNorm(), qb = wp.dot(dp), qc = wp.squaredNorm() - radius_ * radius_;
  if (qa > 0) {
    double disc = qb * qb - qa * qc;
    if (disc >= 0) {
      double root = std::sqrt(disc);
      for (double t : {(-qb - root) / qa, (-qb + root) / qa}) {
        double h = h0 + t * dh;
        if (!(t > 0) || h < 0 || h > length_) continue;
        RayHit hit;
        hit.t = t;
        hit.point = origin + t * direction;
        hit.normal = (wp + t * dp) / radius_;
        hits.push_back(hit);
      }
    }
  }
  if (capped_ && dh != 0) {
    for (double cap : {0.0, length_}) {
      double t = (cap - h0) / dh;
      if (!(t > 0) || (wp + t * dp).norm() > radius_) continue;
      RayHit hit;
      hit.t = t;
      hit.point = origin + t * direction;
      hit.normal = cap == 0 ? Vec3(-axis_) : axis_;
      hits.push_back(hit);
    }
  }
  std::sort(hits.begin(), hits.end(), [](const RayHit& x, const RayHit& y) { return x.t < y.t; });
  // A ray through a rim meets the tube and a cap at one point: report it once.
  double tol = 1e-12 * std::max(radius_, length_);
  std::vector<RayHit> unique;
  for (const RayHit& h : hits)
    if (unique.empty() || h.t - unique.back().t > tol) unique.push_back(h);
  return unique;
}

std::vector<SectionCurve> CylinderSurface::Section(const Vec3& point, const Vec3& normal) const {
  const Vec3 n = normal.normalized();
  const double tol = 1e-12 * std::max(radius_, length_);
  const double un = axis_.dot(n);
  const Vec3 in_plane = axis_ - un * n;  // the axis projected on the plane
  const double c1 = in_plane.norm();     // sine of the angle between axis and normal
  if (c1 < 1e-12) {
    // Plane across the axis: a circle, if it meets the tube at all.
    double h = (point - a_).dot(axis_);
    if (h < 0 || h > length_) return {};
    Vec3 e1 = axis_.unitOrthogonal(), e2 = axis_.cross(e1);
    return {
        Closed(Arc(a_ + h * axis_, e1, e2, radius_, radius_, 0, 2 * M_PI, section_points_), tol)};
  }
  if (std::abs(un) < 1e-12) {
    // Plane along the axis: two straight lines on the tube (a rectangle with the caps).
    double delta = (a_ - point).dot(n);
    if (std::abs(delta) >= radius_) return {};
    double half = std::sqrt(radius_ * radius_ - delta * delta);
    Vec3 side = n.cross(axis_).normalized();
    Vec3 a = a_ - delta * n, b = b_ - delta * n;
    if (capped_)
      return {{{a - half * side, b - half * side, b + half * side, a + half * side}, true}};
    return {{{a - half * side, b - half * side}, false},
            {{a + half * side, b + half * side}, false}};
  }
  // General plane: an ellipse around the point where the axis crosses the plane,
  // semi-axes radius / |u.n| along the projected axis e1 and radius along e2,
  // clipped by the caps' planes (h = 0 and h = length, h = h_star + s c1).
  const double h_star = (point - a_).dot(n) / un;
  const Vec3 centre = a_ + h_star * axis_;
  const Vec3 e1 = in_plane / c1, e2 = n.cross(e1);
  const double semi_a = radius_ / std::abs(un), semi_b = radius_;
  const double s_lo = -h_star / c1, s_hi = (length_ - h_star) / c1;
  const double s_min = std::max(-semi_a, s_lo), s_max = std::min(semi_a, s_hi);
  if (s_min >= s_max) return {};
  const bool cut_min = s_lo > -semi_a, cut_max = s_hi < semi_a;
  if (!cut_min && !cut_max)
    return {Closed(Arc(centre, e1, e2, semi_a, semi_b, 0, 2 * M_PI, section_points_), tol)};
  const double phi_top = std::acos(std::clamp(s_max / semi_a, -1.0, 1.0));
  const double phi_bot = std::acos(std::clamp(s_min / semi_a, -1.0, 1.0));
  // Upper arc (e2 side) from s_max to s_min, lower arc back from s_min to s_max.
  std::vector<Vec3> upper = Arc(centre, e1, e2, semi_a, semi_b, phi_top, phi_bot, section_points_);
  std::vector<Vec3> lower =
      Arc(centre, e1, e2, semi_a, semi_b, 2 * M_PI - phi_bot, 2 * M_PI - phi_top, section_points_);
  if (capped_) {
    std::vector<Vec3> pts;  // the cap chords join the arcs' ends
    Append(&pts, upper, tol);
    Append(&pts, lower, tol);
    return {Closed(std::move(pts), tol)};
  }
  if (cut_min && cut_max) return {{std::move(upper), false}, {std::move(lower), false}};
  std::vector<Vec3> pts;  // one open curve, around the uncut end
  if (cut_min) {
    Append(&pts, lower, tol);
    Append(&pts, upper, tol);
  } else {
    Append(&pts, upper, tol);
    Append(&pts, lower, tol);
  }
  return {{std::move(pts), false}};
}

Vec3 CylinderSurface::BoundsMin() const {
  Vec3 ext = (Vec3::Ones() - axis_.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt() * radius_;
  return a_.cwiseMin(b_) - ext;
}

Vec3 CylinderSurface::BoundsMax() const {
  Vec3 ext = (Vec3::Ones() - axis_.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt() * radius_;
  return a_.cwiseMax(b_) + ext;
}

}  // namespace skeletonlab::testing
