#include "skeletonlab/ops/rotation.h"

#include <algorithm>
#include <cmath>

namespace skeletonlab::ops {

RotationSpec RotationSpec::AxisAngle(const Vec3& axis, double angle_radians) {
  RotationSpec r;
  r.kind = Kind::kAxisAngle;
  r.axis = axis;
  r.angle = angle_radians;
  return r;
}

RotationSpec RotationSpec::Quaternion(double w, double x, double y, double z) {
  RotationSpec r;
  r.kind = Kind::kQuaternion;
  r.w = w;
  r.x = x;
  r.y = y;
  r.z = z;
  return r;
}

StatusOr<Eigen::Quaterniond> ResolveRotation(const RotationSpec& spec) {
  switch (spec.kind) {
    case RotationSpec::Kind::kIdentity:
      return Eigen::Quaterniond::Identity();
    case RotationSpec::Kind::kAxisAngle: {
      if (!spec.axis.allFinite() || !std::isfinite(spec.angle))
        return Status::InvalidArgument("rotation axis or angle is not finite")
            .WithReason("NON_FINITE");
      if (spec.angle == 0) return Eigen::Quaterniond::Identity();
      // Scale first so that tiny (but non-zero) axes normalize without underflow.
      double m = spec.axis.cwiseAbs().maxCoeff();
      if (m == 0)
        return Status::InvalidArgument("rotation axis has length zero").WithReason("ZERO_AXIS");
      Vec3 axis = (spec.axis / m).normalized();
      return Eigen::Quaterniond(Eigen::AngleAxisd(spec.angle, axis));
    }
    case RotationSpec::Kind::kQuaternion: {
      Eigen::Vector4d q(spec.w, spec.x, spec.y, spec.z);
      if (!q.allFinite())
        return Status::InvalidArgument("rotation quaternion is not finite")
            .WithReason("NON_FINITE");
      double m = q.cwiseAbs().maxCoeff();
      if (m == 0)
        return Status::InvalidArgument("rotation quaternion is zero").WithReason("ZERO_QUATERNION");
      q = (q / m).normalized();
      return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    }
  }
  return Status::InvalidArgument("unknown rotation kind").WithReason("UNKNOWN_KIND");
}

}  // namespace skeletonlab::ops
