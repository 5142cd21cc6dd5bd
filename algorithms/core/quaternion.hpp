// Quaternion and rotation helpers ([w x y z], q_eb body -> earth, ENU). Every comparison accepts ±q.
#pragma once

#include "algorithms/core/types.hpp"

namespace imubench {

/// exp of a rotation vector (rad): the quaternion of a rotation by |v| about v/|v|.
Quat quat_exp(const Vec3& rotvec);
/// Rotation vector of q (the shorter way round, so log(q) == log(-q)).
Vec3 quat_log(const Quat& q);
/// Rotation angle (rad, in [0, pi]) between two attitudes; q and -q are the same attitude.
double quat_angle_between(const Quat& a, const Quat& b);
/// Canonical sign: w >= 0 (for output files and comparisons).
Quat quat_canonical(const Quat& q);
/// Rotates v by q: q v q*.
inline Vec3 rotate(const Quat& q, const Vec3& v) { return q * v; }
/// ZYX Euler angles (roll, pitch, yaw) in rad.
Vec3 quat_to_euler_zyx(const Quat& q);
Quat quat_from_euler_zyx(double roll, double pitch, double yaw);
/// Attitude with zero heading whose gravity matches the accelerometer (f_b points up at rest),
/// and, with a magnetometer, whose heading puts the horizontal field on +y (north, ENU).
Quat quat_from_acc_mag(const Vec3& acc_b, const Vec3* mag_b);
/// Normalized Hamilton product integration step: q <- q ⊗ exp(omega_b dt / 2).
Quat quat_integrate(const Quat& q, const Vec3& omega_b, double dt);

/// BROAD error metrics of an estimate against a reference, both q_eb (ENU):
/// q_err = q_est ⊗ q_ref⁻¹; total 2 acos|w|, heading 2 atan|z/w|, inclination 2 acos sqrt(w² + z²).
struct AttitudeError {
  double total_rad, heading_rad, inclination_rad;
};
AttitudeError attitude_error(const Quat& q_est, const Quat& q_ref);

}  // namespace imubench
