#include "client/desktop/view/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void Camera::SetScene(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  QVector3D a(lo[0], lo[1], lo[2]), b(hi[0], hi[1], hi[2]);
  scene_radius_ = std::max(1e-6, 0.5 * static_cast<double>((b - a).length()));
}

std::size_t Camera::Frame(const std::vector<QVector3D>& points, const FrameOptions& o,
                          std::vector<char>* kept_out) {
  const std::size_t n = points.size();
  if (kept_out) kept_out->assign(n, 1);
  if (n == 0) return 0;
  const QVector3D r = Right(), u = Up(), f = Forward();
  // The points in view coordinates: across (right, up) and along the view.
  std::vector<std::array<double, 3>> c(n);
  for (std::size_t i = 0; i < n; ++i)
    c[i] = {QVector3D::dotProduct(points[i], r), QVector3D::dotProduct(points[i], u),
            QVector3D::dotProduct(points[i], f)};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<std::array<double, 2>, 3> keep{{{-kInf, kInf}, {-kInf, kInf}, {-kInf, kInf}}};
  if (o.robust && n >= 100) {
    // Per axis, the range between the quantiles; the bulk's size is the
    // largest of the three. A point farther than that beyond the range on
    // some axis is an outlier: keeping it would at least double the framed
    // extent for a handful of points.
    std::vector<double> v(n);
    const std::size_t a = std::min(n / 2, std::size_t(o.outlier_fraction * double(n)));
    const std::size_t b = n - 1 - a;
    double qlo[3], qhi[3], size = 0;
    for (int k = 0; k < 3; ++k) {
      for (std::size_t i = 0; i < n; ++i) v[i] = c[i][k];
      std::nth_element(v.begin(), v.begin() + a, v.end());
      qlo[k] = v[a];
      std::nth_element(v.begin(), v.begin() + b, v.end());
      qhi[k] = v[b];
      size = std::max(size, qhi[k] - qlo[k]);
    }
    if (size > 0)
      for (int k = 0; k < 3; ++k) keep[k] = {qlo[k] - size, qhi[k] + size};
  }
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  std::vector<char> kept(n, 1);
  std::size_t left_out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      if (c[i][k] < keep[k][0] || c[i][k] > keep[k][1]) kept[i] = 0;
    if (!kept[i]) {
      ++left_out;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c[i][k]);
      hi[k] = std::max(hi[k], c[i][k]);
    }
  }
  double cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
  const double cz = (lo[2] + hi[2]) / 2;
  const double aspect = size_.height() > 0 ? double(size_.width()) / size_.height() : 1.0;
  const double t = std::tan(fov_degrees_ * kPi / 360.0);
  const double keep_in = std::clamp(1.0 - o.margin, 0.05, 1.0);
  const double tx = t * aspect * keep_in, ty = t * keep_in;
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.0});
  // In front of every point, and far enough for the smallest extent asked.
  const double d_min = std::max({(cz - lo[2]) + 0.05 * extent,
                                 o.min_half_extent / std::min(tx, ty), 1e-9});
  // A point at depth (d + dz) projects inside the view when its offsets
  // across are within tan(half angle) of that depth.
  auto distance_for = [&](double x0, double y0) {
    double d = d_min;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      const double dx = std::abs(c[i][0] - x0), dy = std::abs(c[i][1] - y0), dz = c[i][2] - cz;
      d = std::max({d, dx / tx - dz, dy / ty - dz});
    }
    return d;
  };
  double d = distance_for(cx, cy);
  // In perspective the near points look larger: centre what is seen, not the
  // extent (a few passes converge).
  for (int pass = 0; pass < 4; ++pass) {
    double sx0 = kInf, sx1 = -kInf, sy0 = kInf, sy1 = -kInf;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept[i]) continue;
      const double depth = std::max(d + c[i][2] - cz, 1e-12);
      const double sx = (c[i][0] - cx) / depth, sy = (c[i][1] - cy) / depth;
      sx0 = std::min(sx0, sx);
      sx1 = std::max(sx1, sx);
      sy0 = std::min(sy0, sy);
      sy1 = std::max(sy1, sy);
    }
    const double mx = (sx0 + sx1) / 2, my = (sy0 + sy1) / 2;
    if (std::abs(mx) < 1e-4 * tx && std::abs(my) < 1e-4 * ty) break;
    cx += mx * d;
    cy += my * d;
    d = distance_for(cx, cy);
  }
  target_ = r * float(cx) + u * float(cy) + f * float(cz);
  distance_ = d;
  if (kept_out) *kept_out = std::move(kept);
  return left_out;
}

void Camera::ZoomBy(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) return;
  distance_ = std::clamp(distance_ / factor, scene_radius_ * 1e-4, scene_radius_ * 1e3);
}

void Camera::SetPreset(Preset preset) {
  switch (preset) {
    case Preset::kFront:
      SetOrientation(0, 0);
      break;
    case Preset::kSide:
      SetOrientation(kPi / 2, 0);
      break;
    case Preset::kTop:
      SetOrientation(0, kPi / 2);
      break;
  }
}

void Camera::SetOrientation(double yaw, double pitch) {
  yaw_ = std::remainder(yaw, 2 * kPi);
  pitch_ = std::clamp(pitch, -kPi / 2, kPi / 2);
}

void Camera::Orbit(double dx, double dy) { SetOrientation(yaw_ - dx * 0.008, pitch_ + dy * 0.008); }

void Camera::Pan(double dx, double dy) {
  double s = WorldPerPixel(distance_);
  target_ += Right() * float(-dx * s) + Up() * float(dy * s);
}

void Camera::Zoom(double steps) {
  distance_ =
      std::clamp(distance_ * std::pow(0.85, steps), scene_radius_ * 1e-4, scene_radius_ * 1e3);
}

void Camera::ZoomAt(QPointF screen, double steps) {
  QVector3D before = OnViewPlane(screen, target_);
  Zoom(steps);
  QVector3D after = OnViewPlane(screen, target_);
  target_ += before - after;
}

QVector3D Camera::Forward() const {
  // From the target to the eye is (cos p sin y, sin p, cos p cos y).
  return -QVector3D(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_),
                    std::cos(pitch_) * std::cos(yaw_));
}

QVector3D Camera::Up() const {
  return QVector3D(-std::sin(pitch_) * std::sin(yaw_), std::cos(pitch_),
                   -std::sin(pitch_) * std::cos(yaw_));
}

QVector3D Camera::Right() const { return QVector3D::crossProduct(Forward(), Up()).normalized(); }

QVector3D Camera::Eye() const { return target_ - Forward() * float(distance_); }

QMatrix4x4 Camera::View() const {
  QMatrix4x4 m;
  m.lookAt(Eye(), target_, Up());
  return m;
}

QMatrix4x4 Camera::Projection() const {
  QMatrix4x4 m;
  double aspect = size_.height() > 0 ? double(size_.width()) / size_.height() : 1.0;
  double reach = std::max(scene_radius_ * 2.5, distance_ * 0.01);
  double near_plane = std::max(distance_ - reach, distance_ * 1e-3);
  double far_plane = distance_ + reach;
  m.perspective(float(fov_degrees_), float(aspect), float(near_plane), float(far_plane));
  return m;
}

QPointF Camera::Project(const QVector3D& world, double* depth) const {
  QVector4D clip = ViewProjection() * QVector4D(world, 1.0f);
  if (depth) *depth = clip.w();
  if (std::abs(clip.w()) < 1e-12) return QPointF(-1e9, -1e9);
  double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return QPointF((x + 1) * 0.5 * size_.width(), (1 - y) * 0.5 * size_.height());
}

void Camera::Ray(QPointF screen, QVector3D* origin, QVector3D* direction) const {
  double aspect = size_.height() > 0 ? double(size_.width()) / size_.height() : 1.0;
  double t = std::tan(fov_degrees_ * kPi / 360.0);
  double x = (2 * screen.x() / std::max(1, size_.width()) - 1) * t * aspect;
  double y = (1 - 2 * screen.y() / std::max(1, size_.height())) * t;
  *origin = Eye();
  *direction = (Forward() + Right() * float(x) + Up() * float(y)).normalized();
}

QVector3D Camera::OnViewPlane(QPointF screen, const QVector3D& point) const {
  QVector3D o, d;
  Ray(screen, &o, &d);
  QVector3D f = Forward();
  double denom = QVector3D::dotProduct(d, f);
  if (std::abs(denom) < 1e-9) return point;
  double t = QVector3D::dotProduct(point - o, f) / denom;
  return o + d * float(t);
}

double Camera::WorldPerPixel(double depth) const {
  double t = std::tan(fov_degrees_ * kPi / 360.0);
  return 2 * depth * t / std::max(1, size_.height());
}

}  // namespace skeletonlab::desktop
