#include "client/desktop/tools/command_parts.h"

#include <algorithm>

namespace skeletonlab::desktop {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

v1::Vec3 Vec(QVector3D v) {
  v1::Vec3 out;
  out.set_x(v.x());
  out.set_y(v.y());
  out.set_z(v.z());
  return out;
}

v1::Link ToLink(LinkPair l) {
  v1::Link out;
  out.set_a(std::min(l.first, l.second));
  out.set_b(std::max(l.first, l.second));
  return out;
}

v1::Rotation AxisAngle(QVector3D axis, double degrees) {
  v1::Rotation r;
  *r.mutable_axis_angle()->mutable_axis() = Vec(axis);
  r.mutable_axis_angle()->set_angle(degrees * kPi / 180.0);
  return r;
}

v1::Rotation Rotation(QQuaternion q) {
  v1::Rotation r;
  v1::Quaternion* out = r.mutable_quaternion();
  out->set_w(q.scalar());
  out->set_x(q.x());
  out->set_y(q.y());
  out->set_z(q.z());
  return r;
}

}  // namespace skeletonlab::desktop
