#include "client/desktop/view/camera.h"

#include <algorithm>
#include <cmath>

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void Camera::Fit(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  QVector3D a(lo[0], lo[1], lo[2]), b(hi[0], hi[1], hi[2]);
  target_ = (a + b) * 0.5f;
  scene_radius_ = std::max(1e-6, 0.5 * static_cast<double>((b - a).length()));
  // The box's half extents across and along the current view direction.
  const QVector3D r = Right(), u = Up(), f = Forward();
  double half_w = 0, half_h = 0, half_d = 0;
  for (int corner = 0; corner < 8; ++corner) {
    QVector3D c((corner & 1) ? b.x() : a.x(), (corner & 2) ? b.y() : a.y(),
                (corner & 4) ? b.z() : a.z());
    QVector3D d = c - target_;
    half_w = std::max(half_w, std::abs(double(QVector3D::dotProduct(d, r))));
    half_h = std::max(half_h, std::abs(double(QVector3D::dotProduct(d, u))));
    half_d = std::max(half_d, std::abs(double(QVector3D::dotProduct(d, f))));
  }
  double aspect = size_.height() > 0 ? double(size_.width()) / size_.height() : 1.0;
  double t = std::tan(fov_degrees_ * kPi / 360.0);
  // The box's nearest face fills the view, with a margin.
  double fit = std::max(half_h / t, half_w / (t * aspect)) * 1.08;
  distance_ = std::max(fit + half_d, scene_radius_ * 1e-3);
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
