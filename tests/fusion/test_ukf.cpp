// ukf (docs/studies/orientation.md#ukf, #tests): the unscented measurement linearisation equals the
// Jacobian of h, the prediction keeps the mean and adds Q exactly, gyro-only propagation is
// strapdown, and the filter tracks static and moving attitudes with noise.
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/ukf.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
Ukf make_ukf(const ParamSet& ps = {}) { return Ukf(Ukf::param_table().parse(ps, "ukf")); }

double incl_rms_deg(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  double m = 0.0;
  for (std::size_t k = n0; k < s.size(); ++k) m += std::pow(rad2deg(attitude_error(out.q_eb[k], s.truth->q_eb[k]).inclination_rad), 2);
  return std::sqrt(m / static_cast<double>(s.size() - n0));
}
double total_rms_deg(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  double m = 0.0;
  for (std::size_t k = n0; k < s.size(); ++k) m += std::pow(rad2deg(attitude_error(out.q_eb[k], s.truth->q_eb[k]).total_rad), 2);
  return std::sqrt(m / static_cast<double>(s.size() - n0));
}
}  // namespace

TEST(Ukf, MeasurementLinearisationMatchesCentralDifferencesTo1e6Rel) {
  const Ukf f = make_ukf();
  const Quat q = quat_from_euler_zyx(0.4, -0.7, 2.1);
  const Vec3 m_e(0.0, std::cos(1.0), -std::sin(1.0));
  Eigen::Matrix3d P;
  P << 0.02, 0.003, -0.001, 0.003, 0.01, 0.002, -0.001, 0.002, 0.03;
  const Ukf::Moments mo = f.measurement_moments(q, P, &m_e);
  // Statistical linearisation H = Pxzᵀ P⁻¹ (6×3).
  const Eigen::Matrix<double, 6, 3> H_ut = mo.Pxz.transpose() * P.inverse();
  Eigen::Matrix<double, 6, 3> H_num;
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    const Vec3 d = Vec3::Unit(j) * h;
    H_num.col(j) = (Ukf::measure(q * quat_exp(d), &m_e) - Ukf::measure(q * quat_exp(-d), &m_e)) / (2 * h);
  }
  EXPECT_LT((H_ut - H_num).norm() / H_num.norm(), 1e-6);
  // Scaled-UT identity: Pzz = H P Hᵀ + β m mᵀ, m = z̄ − h(q) the second-order mean shift ½ tr(∇²h P)
  // (the β = 2 term is the Gaussian fourth-moment correction; it is 2.5 % of Pzz here).
  const Eigen::Matrix<double, 6, 1> m = mo.z_mean - Ukf::measure(q, &m_e);
  const Eigen::Matrix<double, 6, 6> Pzz = H_num * P * H_num.transpose() + 2.0 * m * m.transpose();
  EXPECT_LT((mo.Pzz - Pzz).norm() / Pzz.norm(), 1e-5);
}

TEST(Ukf, PredictionKeepsTheMeanTo1e12AndAddsQExactly) {
  Ukf f = make_ukf({{"sigma_w", 0.05}});
  const Quat q0 = quat_from_euler_zyx(0.3, 0.2, -1.0);
  f.reset(100.0, &q0);
  const double dt = 0.01;
  for (int k = 0; k < 100; ++k) f.update(Vec3::Zero(), Vec3::Zero(), nullptr, dt);  // |a| = 0: no measurement
  EXPECT_LT(quat_angle_between(f.q_eb(), q0), 1e-12);
  const double expected = 3 * 0.1 + 100 * 3 * std::pow(0.05 * dt, 2);
  EXPECT_NEAR(f.internals().p_trace, expected, 1e-9 * expected);
}

TEST(Ukf, GyroOnlyPropagationIsStrapdownTo1e9) {
  Ukf f = make_ukf();
  const Quat q0 = quat_from_euler_zyx(-0.2, 0.5, 0.7);
  f.reset(100.0, &q0);
  Quat ref = q0;
  const Vec3 w(0.4, -1.1, 0.6);
  for (int k = 0; k < 500; ++k) {
    f.update(w, Vec3::Zero(), nullptr, 0.01);
    ref = quat_integrate(ref, w, 0.01);
  }
  EXPECT_LT(quat_angle_between(f.q_eb(), ref), 1e-9);
}

TEST(Ukf, NoisyTumbleTotalErrorBelow2DegAfter10s) {
  SignalOptions o;
  o.fs_hz = 100.0;
  o.duration_s = 60.0;
  o.gyr_noise_rad_s = deg2rad(0.2);
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), Vec3(0.3, -0.2, 0.25), o);
  const FilterOutput out = make_filter("ukf")->run(s);
  EXPECT_LT(total_rms_deg(out, s, 1000), 2.0);
  EXPECT_LT(incl_rms_deg(out, s, 1000), 1.0);
  // 6d: inclination only (heading is unobservable without the field).
  const FilterOutput out6 = make_filter("ukf", {{"mode", std::string("6d")}})->run(s);
  EXPECT_LT(incl_rms_deg(out6, s, 1000), 1.0);
}

TEST(Ukf, FromAWrongStartConvergesWithin1DegIn10s) {
  SignalOptions o;
  o.fs_hz = 100.0;
  o.duration_s = 30.0;
  const ImuSeries s = make_static_series(0.5, -0.4, 1.2, o);
  Ukf f = make_ukf();
  const Quat wrong = quat_from_euler_zyx(0.0, 0.0, 0.0);
  f.prepare(s);
  f.reset(s.fs_hz, &wrong);
  for (std::size_t k = 0; k < s.size(); ++k) f.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
  EXPECT_LT(rad2deg(quat_angle_between(f.q_eb(), s.truth->q_eb.back())), 1.0);
}
