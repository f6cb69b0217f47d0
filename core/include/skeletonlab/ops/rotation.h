// RotationSpec: how an operation's parameters name a rotation (transform, paste,
// pose, transform-all), and its conversion to a unit quaternion.
//
// A rotation is given either as an axis and an angle (radians, right-handed
// about the axis), or as a quaternion (w, x, y, z) that is normalized here. The
// default is the identity.
//
// ResolveRotation returns INVALID_ARGUMENT (reason NON_FINITE) for a non-finite
// component, (ZERO_AXIS) for an axis of length zero with a non-zero angle, and
// (ZERO_QUATERNION) for the quaternion (0, 0, 0, 0).
// REQUIRES: nothing; every input is checked.
#pragma once

#include <Eigen/Geometry>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/status.h"

namespace skeletonlab::ops {

struct RotationSpec {
  enum class Kind { kIdentity, kAxisAngle, kQuaternion };
  Kind kind = Kind::kIdentity;
  Vec3 axis = Vec3::UnitZ();          // kAxisAngle: any non-zero length, normalized here
  double angle = 0;                   // kAxisAngle: radians
  double w = 1, x = 0, y = 0, z = 0;  // kQuaternion: any non-zero norm

  static RotationSpec Identity() { return {}; }
  static RotationSpec AxisAngle(const Vec3& axis, double angle_radians);
  static RotationSpec Quaternion(double w, double x, double y, double z);
};

// The unit quaternion of `spec`, or INVALID_ARGUMENT as described above.
StatusOr<Eigen::Quaterniond> ResolveRotation(const RotationSpec& spec);

}  // namespace skeletonlab::ops
