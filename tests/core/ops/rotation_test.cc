#include "skeletonlab/ops/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "testing/test_util.h"

namespace skeletonlab {
namespace {

using ops::ResolveRotation;
using ops::RotationSpec;

void ExpectNear(const Vec3& got, const Vec3& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, 1e-12) << got.transpose() << " vs " << want.transpose();
}

TEST(RotationSpecTest, ResolvesAxisAngleAndNormalizesQuaternions) {
  StatusOr<Eigen::Quaterniond> id = ResolveRotation(RotationSpec::Identity());
  ASSERT_OK(id);
  EXPECT_EQ(id->coeffs(), Eigen::Quaterniond::Identity().coeffs());
  StatusOr<Eigen::Quaterniond> aa =
      ResolveRotation(RotationSpec::AxisAngle(Vec3(0, 0, 5), M_PI / 2));
  ASSERT_OK(aa);
  ExpectNear(*aa * Vec3(1, 0, 0), Vec3(0, 1, 0));
  double h = std::sqrt(0.5);
  StatusOr<Eigen::Quaterniond> q = ResolveRotation(RotationSpec::Quaternion(3 * h, 0, 0, 3 * h));
  ASSERT_OK(q);
  EXPECT_NEAR(q->norm(), 1.0, 1e-15);
  ExpectNear(*q * Vec3(1, 0, 0), Vec3(0, 1, 0));
  // Tiny but non-zero inputs still normalize.
  StatusOr<Eigen::Quaterniond> tiny = ResolveRotation(RotationSpec::Quaternion(0, 1e-300, 0, 0));
  ASSERT_OK(tiny);
  ExpectNear(*tiny * Vec3(0, 1, 0), Vec3(0, -1, 0));
  // A zero axis is harmless with a zero angle.
  EXPECT_OK(ResolveRotation(RotationSpec::AxisAngle(Vec3::Zero(), 0)));
}

TEST(RotationSpecTest, RefusesZeroAndNonFiniteRotations) {
  double nan = std::numeric_limits<double>::quiet_NaN();
  StatusOr<Eigen::Quaterniond> zq = ResolveRotation(RotationSpec::Quaternion(0, 0, 0, 0));
  EXPECT_CODE(zq, kInvalidArgument);
  EXPECT_EQ(zq.status().reason(), "ZERO_QUATERNION");
  StatusOr<Eigen::Quaterniond> za = ResolveRotation(RotationSpec::AxisAngle(Vec3::Zero(), 1));
  EXPECT_CODE(za, kInvalidArgument);
  EXPECT_EQ(za.status().reason(), "ZERO_AXIS");
  EXPECT_CODE(ResolveRotation(RotationSpec::Quaternion(nan, 0, 0, 1)), kInvalidArgument);
  EXPECT_CODE(ResolveRotation(RotationSpec::AxisAngle(Vec3(0, 0, 1), nan)), kInvalidArgument);
  EXPECT_CODE(ResolveRotation(RotationSpec::AxisAngle(Vec3(nan, 0, 1), 1)), kInvalidArgument);
}

}  // namespace
}  // namespace skeletonlab
