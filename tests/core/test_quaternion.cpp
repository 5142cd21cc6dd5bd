#include <gtest/gtest.h>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/filter.hpp"
#include "algorithms/core/quaternion.hpp"

namespace imubench {
namespace {

TEST(Quaternion, AngleBetweenAcceptsPlusMinusQ) {
  const Quat q = quat_from_euler_zyx(0.1, -0.4, 2.0);
  const Quat minus(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(quat_angle_between(q, minus), 0.0, 1e-12);
  EXPECT_NEAR(quat_angle_between(q, q * quat_exp(Vec3(0, 0, 0.3))), 0.3, 1e-12);
}

TEST(Quaternion, ExpLogRoundTrip) {
  const Vec3 v(0.3, -1.2, 0.5);
  EXPECT_NEAR((quat_log(quat_exp(v)) - v).norm(), 0.0, 1e-12);
}

TEST(Quaternion, EulerZyxRoundTrip) {
  const Vec3 e(0.2, -0.3, 1.7);
  EXPECT_NEAR((quat_to_euler_zyx(quat_from_euler_zyx(e.x(), e.y(), e.z())) - e).norm(), 0.0, 1e-12);
}

TEST(Quaternion, AccMagInitialisationIsEnu) {
  const Earth earth;
  const Quat q_true = quat_from_euler_zyx(0.2, -0.1, 0.7);
  const Vec3 f_b = q_true.conjugate() * Vec3(0, 0, earth.gravity_m_s2);
  const Vec3 m_b = q_true.conjugate() * earth.m_e();
  EXPECT_NEAR(quat_angle_between(quat_from_acc_mag(f_b, &m_b), q_true), 0.0, 1e-12);
}

TEST(Quaternion, BroadErrorSplitsHeadingAndInclination) {
  const Quat ref = quat_from_euler_zyx(0.3, 0.2, 1.0);
  const Quat est = quat_exp(Vec3(0, 0, 0.1)) * ref;  // earth-frame heading error only
  const AttitudeError e = attitude_error(est, ref);
  EXPECT_NEAR(e.total_rad, 0.1, 1e-12);
  EXPECT_NEAR(e.heading_rad, 0.1, 1e-12);
  EXPECT_NEAR(e.inclination_rad, 0.0, 1e-7);
}

TEST(Quaternion, LimbAngleOfPitchRotation) {
  // q_eb = Ry(theta): the accelerometer angle atan2(-f_x, f_z) equals theta.
  const double theta = deg2rad(35.0);
  EXPECT_NEAR(limb_angle_of(Quat(Eigen::AngleAxisd(theta, Vec3::UnitY()))), theta, 1e-12);
}

}  // namespace
}  // namespace imubench
