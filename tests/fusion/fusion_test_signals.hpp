// Test signals built from analytic rotations (the tests do not depend on the synthesizer).
#pragma once

#include <cmath>
#include <functional>
#include <random>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/core/types.hpp"

namespace imubench::test {

struct SignalOptions {
  double fs_hz = 100.0;
  double duration_s = 60.0;
  double gyr_noise_rad_s = 0.0;
  double acc_noise_m_s2 = 0.0;
  double mag_noise_ut = 0.0;
  Vec3 gyr_bias_rad_s = Vec3::Zero();
  bool mag = true;
  unsigned seed = 1;
};

/// Series of a body whose attitude q_eb(t) and body rate omega_b(t) are given analytically, with no
/// linear acceleration: acc = R(q)ᵀ g_up, mag = R(q)ᵀ m_e. Truth q_eb and angle (pitch) attached.
inline ImuSeries make_rotation_series(const std::function<Quat(double)>& q_of_t,
                                      const std::function<Vec3(double)>& omega_b_of_t, const SignalOptions& o) {
  ImuSeries s;
  s.fs_hz = o.fs_hz;
  s.has_mag = o.mag;
  const Earth earth;
  const Vec3 up = Vec3(0, 0, earth.gravity_m_s2);
  const Vec3 m_e = earth.m_e();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  auto noise = [&](double sd) { return Vec3(sd * nd(rng), sd * nd(rng), sd * nd(rng)); };
  Truth truth;
  const auto n = static_cast<std::size_t>(o.duration_s * o.fs_hz);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / o.fs_hz;
    const Quat q = q_of_t(t).normalized();
    s.t_s.push_back(t);
    s.gyr_b.push_back(omega_b_of_t(t) + o.gyr_bias_rad_s + noise(o.gyr_noise_rad_s));
    s.acc_b.push_back(q.conjugate() * up + noise(o.acc_noise_m_s2));
    if (o.mag) s.mag_b.push_back(q.conjugate() * m_e + noise(o.mag_noise_ut));
    truth.q_eb.push_back(q);
    const Vec3 v = q.conjugate() * Vec3::UnitZ();
    truth.angle_rad.push_back(std::atan2(-v.x(), std::sqrt(v.y() * v.y() + v.z() * v.z())));
  }
  s.truth = std::move(truth);
  return s;
}

/// Constant attitude (roll, pitch, yaw in rad).
inline ImuSeries make_static_series(double roll, double pitch, double yaw, const SignalOptions& o) {
  const Quat q = quat_from_euler_zyx(roll, pitch, yaw);
  return make_rotation_series([q](double) { return q; }, [](double) { return Vec3::Zero(); }, o);
}

/// Limb pitch θ(t) = a sin(2π f t) + c about body y (rate θ̇ on gyro y).
inline ImuSeries make_pitch_series(double amp_rad, double f_hz, double offset_rad, const SignalOptions& o) {
  const double w = 2.0 * kPi * f_hz;
  return make_rotation_series(
      [=](double t) { return Quat(Eigen::AngleAxisd(offset_rad + amp_rad * std::sin(w * t), Vec3::UnitY())); },
      [=](double t) { return Vec3(0.0, amp_rad * w * std::cos(w * t), 0.0); }, o);
}

/// Slow 3-D rotation: constant body rate omega_b from q0 (exact: q(t) = q0 ⊗ exp(ω t)).
inline ImuSeries make_constant_rate_series(const Quat& q0, const Vec3& omega_b, const SignalOptions& o) {
  return make_rotation_series([=](double t) { return q0 * quat_exp(omega_b * t); }, [=](double) { return omega_b; },
                              o);
}

}  // namespace imubench::test
