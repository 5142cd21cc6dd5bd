// Behavioural tests looped over every registered filter (docs/studies/orientation.md#tests,
// "Static and slow rotation"), on signals built from analytic rotations: static attitudes with
// noise and a constant gyro bias, and a slow rotation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "algorithms/core/orientation_metrics.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
std::vector<std::string> filter_names() {
  std::vector<std::string> v;
  for (const auto& a : algorithms())
    if (a.family == Family::filter) v.push_back(a.name);
  return v;
}

// RMS errors over samples k >= n0 (single-frame filters carry the per-sample acc noise, so a
// maximum would test the noise tail, not convergence).
double max_angle_err_deg(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  return angle_rmse_deg(out.angle_rad, s.truth->angle_rad, n0);
}
double max_incl_err_deg(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  double m = 0.0;
  for (std::size_t k = n0; k < s.size(); ++k) m += std::pow(rad2deg(attitude_error(out.q_eb[k], s.truth->q_eb[k]).inclination_rad), 2);
  return std::sqrt(m / static_cast<double>(s.size() - n0));
}
const TestHints& hints(const std::string& name) { return find_algorithm(name)->descriptor.tests; }
// The parameters a filter's behavioural tests run with (its descriptor's test hints; e.g. the
// adaptive filters' 300 deg input offset).
const ParamSet& test_params(const std::string& name) { return hints(name).params; }
SignalOptions noisy(double fs) {
  SignalOptions o;
  o.fs_hz = fs;
  o.gyr_noise_rad_s = deg2rad(0.2);
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  o.gyr_bias_rad_s = Vec3(deg2rad(0.5), deg2rad(0.5), deg2rad(-0.5));
  return o;
}
}  // namespace

TEST(FilterRegistry, EveryFilterIsListedAndBuildsAtDefaults) {
  const auto names = filter_names();
  EXPECT_GE(names.size(), 20u);
  for (const auto& n : names) EXPECT_NO_THROW((void)make_filter(n)) << n;
}

// A filter whose gain lags a ramp (the RLS family at L = 1, an exponentially weighted LS gain on θg)
// trails θg(t) under a gyro bias b by b · dt · ramp_lag_samples (λ/(1 − λ), the weights' mean age):
// 1.24 deg at the default λ = 0.99 and 40 Hz, 0.17 deg at 285.714 Hz. Where that lag exceeds
// 0.75 deg the filter cannot meet 1 deg by design, and the test checks the lag instead (measured
// 1.16-1.18 deg at 40 Hz).
double ramp_lag_deg(const std::string& name, double fs, double bias_dps) { return bias_dps / fs * hints(name).ramp_lag_samples; }

TEST(FilterRegistry, StaticLimbAngleConvergesWithin1DegAfter20s) {
  for (double fs : {40.0, 285.714}) {
    SignalOptions o = noisy(fs);
    o.gyr_bias_rad_s = Vec3(0, deg2rad(0.5), 0);
    const std::size_t n0 = static_cast<std::size_t>(20.0 * fs);
    for (const auto& name : filter_names()) {
      if (find_algorithm(name)->descriptor.kind != AlgorithmKind::limb_angle_filter) continue;
      const double lag = ramp_lag_deg(name, fs, 0.5);
      for (double pitch : {0.0, 30.0, -50.0}) {
        const ImuSeries s = make_static_series(0.0, deg2rad(pitch), deg2rad(40.0), o);
        const FilterOutput out = make_filter(name, test_params(name))->run(s);
        const double err = max_angle_err_deg(out, s, n0);
        if (lag > 0.75)
          EXPECT_NEAR(err, lag, 0.15) << name << " fs=" << fs << " pitch=" << pitch << " (ramp lag by design)";
        else
          EXPECT_LT(err, 1.0) << name << " fs=" << fs << " pitch=" << pitch;
      }
    }
  }
}

// The complementary filters without a bias state whose gain keeps the published default
// (TestHints::proportional_gain k): a constant bias b leaves the inclination lag asin(|b⊥| / k)
// (b⊥ the part of b across gravity; the heading axis is corrected by the magnetometer), 1.4-1.7 deg
// for k = 0.5.
double proportional_lag_deg(const std::string& name, const Vec3& bias_b, const Quat& q_eb) {
  const double k = hints(name).proportional_gain;
  if (k <= 0.0) return 0.0;
  const Vec3 up = q_eb.conjugate() * Vec3::UnitZ();
  return rad2deg(std::asin((bias_b - bias_b.dot(up) * up).norm() / k));
}

// 3-D filters under a 0.5 deg/s gyro bias on every axis (the 1-D filters are checked by
// StaticLimbAngleConvergesWithin1DegAfter20s). Filters without a bias state hold a lag error
// ≈ |b| τ: that is why mahony defaults to Ki > 0 and ukf/ekf use σ_obs = 0.01 (τ ≈ 0.5 s); where
// the published default gain is kept (TestHints::proportional_gain), the test checks the lag instead.
TEST(FilterRegistry, StaticConvergesWithin1DegAfter20s) {
  for (double fs : {40.0, 285.714}) {
    SignalOptions o = noisy(fs);
    const std::size_t n0 = static_cast<std::size_t>(20.0 * fs);
    for (const auto& name : filter_names()) {
      if (find_algorithm(name)->descriptor.kind != AlgorithmKind::attitude_filter) continue;
      o.gyr_bias_rad_s = Vec3(deg2rad(0.5), deg2rad(0.5), deg2rad(-0.5));
      double worst = 0.0;
      for (auto [roll, pitch] : {std::pair{0.0, 0.0}, {30.0, -20.0}, {-60.0, 45.0}, {170.0, 10.0}}) {
        const ImuSeries s = make_static_series(deg2rad(roll), deg2rad(pitch), deg2rad(40.0), o);
        const FilterOutput out = make_filter(name)->run(s);
        if (!hints(name).converges) {
          // An uncorrected integrator: its drift must match bias · t instead.
          const double drift = rad2deg(quat_angle_between(out.q_eb.back(), s.truth->q_eb.back()));
          const double expected = rad2deg(o.gyr_bias_rad_s.norm()) * (s.t_s.back() + 1.0 / fs);
          EXPECT_NEAR(drift, expected, 0.05 * expected + 1.0) << name;
          continue;
        }
        const double err = max_incl_err_deg(out, s, n0);
        worst = std::max(worst, err);
        if (const double lag = proportional_lag_deg(name, o.gyr_bias_rad_s, s.truth->q_eb.back()); lag > 0.0)
          EXPECT_NEAR(err, lag, 0.15) << name << " fs=" << fs << " roll=" << roll << " pitch=" << pitch << " (lag by design)";
        else
          EXPECT_LT(err, 1.0) << name << " fs=" << fs << " roll=" << roll << " pitch=" << pitch;
      }
      if (hints(name).converges) std::printf("[ %s ] fs=%g worst inclination RMS after 20 s %.3f deg\n", name.c_str(), fs, worst);
    }
  }
}

TEST(FilterRegistry, SlowRotationInclinationWithin2DegAfter10s) {
  SignalOptions o;
  o.fs_hz = 100.0;
  o.duration_s = 60.0;
  const Vec3 w = Vec3(0.3, -0.2, 0.25);  // rad/s: a slow tumble through many attitudes
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), w, o);
  for (const auto& name : filter_names()) {
    if (find_algorithm(name)->descriptor.kind == AlgorithmKind::limb_angle_filter) continue;  // 1-D: a rotation about body y only
    const FilterOutput out = make_filter(name)->run(s);
    EXPECT_LT(max_incl_err_deg(out, s, 1000), 2.0) << name;
  }
}

TEST(FilterRegistry, OutputsAreUnitQuaternionsWithoutSignFlips) {
  SignalOptions o = noisy(100.0);
  o.duration_s = 20.0;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.5, 0.2, -2.0), Vec3(0.1, 0.2, 0.4), o);
  for (const auto& name : filter_names()) {
    const FilterOutput out = make_filter(name)->run(s);
    for (std::size_t k = 1; k < out.q_eb.size(); ++k) {
      ASSERT_NEAR(out.q_eb[k].norm(), 1.0, 1e-6) << name;
      ASSERT_GT(out.q_eb[k].coeffs().dot(out.q_eb[k - 1].coeffs()), 0.0) << name << " sign flip at " << k;
    }
  }
}

// run() (a filter's batch path where it has one) equals update() sample by sample, bit for bit.
TEST(FilterRegistry, RunEqualsStreamingBitwise) {
  SignalOptions o = noisy(100.0);
  o.duration_s = 20.0;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.5, 0.2, -2.0), Vec3(0.1, 0.2, 0.4), o);
  for (const auto& name : filter_names()) {
    const FilterOutput batch = make_filter(name, test_params(name))->run(s);
    const FilterOutput stream = make_filter(name, test_params(name))->run_streaming(s, true, true);
    ASSERT_EQ(batch.q_eb.size(), stream.q_eb.size()) << name;
    for (std::size_t k = 0; k < s.size(); ++k) {
      ASSERT_EQ(batch.q_eb[k].coeffs(), stream.q_eb[k].coeffs()) << name << " sample " << k;
      ASSERT_EQ(batch.angle_rad[k], stream.angle_rad[k]) << name << " sample " << k;
    }
  }
}

TEST(OrientationMetrics, BroadErrorAcceptsPlusMinusQAndRemovesHeadingOffsetTo1e9) {
  std::vector<Quat> ref, est, neg;
  const Quat off(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  for (int k = 0; k < 100; ++k) {
    const Quat q = quat_from_euler_zyx(0.01 * k, -0.02 * k, 0.03 * k);
    ref.push_back(q);
    est.push_back(off * q);
    neg.push_back(Quat(-q.w(), -q.x(), -q.y(), -q.z()));
  }
  const auto r = broad_rmse(est, ref, {});
  EXPECT_NEAR(r.heading_deg, rad2deg(0.3), 1e-9);
  EXPECT_NEAR(r.inclination_deg, 0.0, 1e-6);
  EXPECT_NEAR(broad_rmse(est, ref, {}, true).total_deg, 0.0, 1e-6);
  EXPECT_NEAR(broad_rmse(neg, ref, {}).total_deg, 0.0, 1e-6);
}
