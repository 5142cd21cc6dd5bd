#include "algorithms/core/quaternion.hpp"

#include <algorithm>
#include <cmath>

namespace imubench {

Quat quat_exp(const Vec3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) {
    Quat q(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z());
    return q.normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Quat(std::cos(0.5 * angle), s * v.x(), s * v.y(), s * v.z());
}

Vec3 quat_log(const Quat& q_in) {
  const Quat q = quat_canonical(q_in);
  const Vec3 v = q.vec();
  const double sn = v.norm();
  if (sn < 1e-15) return 2.0 * v;
  return 2.0 * std::atan2(sn, q.w()) / sn * v;
}

double quat_angle_between(const Quat& a, const Quat& b) {
  // 2 atan2(|vec|, |w|) of the relative rotation is accurate near 0 where 2 acos(d) is not.
  const Quat r = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(r.vec().norm(), std::abs(r.w()));
}

Quat quat_canonical(const Quat& q) {
  if (q.w() < 0.0) return Quat(-q.w(), -q.x(), -q.y(), -q.z());
  return q;
}

Vec3 quat_to_euler_zyx(const Quat& q_in) {
  const Quat q = q_in.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

Quat quat_from_euler_zyx(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

Quat quat_from_acc_mag(const Vec3& acc_b, const Vec3* mag_b) {
  const Vec3 up_b = acc_b.normalized();  // at rest the accelerometer measures +g along earth up
  Vec3 east_b, north_b;
  if (mag_b != nullptr && mag_b->norm() > 0.0) {
    east_b = mag_b->cross(up_b);  // m x up points east for a field with a northward component
    if (east_b.norm() < 1e-9) east_b = up_b.unitOrthogonal();
    east_b.normalize();
    north_b = up_b.cross(east_b);
  } else {
    // zero heading: keep body x as close to east as the tilt allows
    east_b = Vec3::UnitX() - up_b * up_b.x();
    if (east_b.norm() < 1e-9) east_b = up_b.unitOrthogonal();
    east_b.normalize();
    north_b = up_b.cross(east_b);
  }
  Mat3 R_be;  // rows are earth axes in body coordinates: R_eb^T
  R_be.row(0) = east_b.transpose();
  R_be.row(1) = north_b.transpose();
  R_be.row(2) = up_b.transpose();
  return Quat(Mat3(R_be)).normalized();
}

Quat quat_integrate(const Quat& q, const Vec3& omega_b, double dt) { return (q * quat_exp(omega_b * dt)).normalized(); }

AttitudeError attitude_error(const Quat& q_est, const Quat& q_ref) {
  const Quat e = (q_est.normalized() * q_ref.normalized().conjugate()).normalized();
  const double w = std::abs(e.w());
  AttitudeError out{};
  out.total_rad = 2.0 * std::acos(std::min(1.0, w));
  out.heading_rad = 2.0 * std::atan(std::abs(e.w()) > 0 ? std::abs(e.z() / e.w()) : INFINITY);
  out.inclination_rad = 2.0 * std::acos(std::min(1.0, std::sqrt(e.w() * e.w() + e.z() * e.z())));
  return out;
}

}  // namespace imubench
