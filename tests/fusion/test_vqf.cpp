// vqf behaviour: static convergence and heading stability, rest bias estimation under a constant
// gyro bias, slow-rotation tracking, magnetic disturbance rejection, the two forms, state get/set
// (the per-sample agreement with the authors' library is test_vqf_reference_data.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/vqf.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
#include "fusion/internals_check.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
SignalOptions noisy(double fs) {
  SignalOptions o;
  o.fs_hz = fs;
  o.gyr_noise_rad_s = deg2rad(0.2);
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  return o;
}

struct Errors {
  double incl_rms_deg = 0.0, total_rms_deg = 0.0, heading_max_deg = 0.0;
};
Errors errors(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  Errors e;
  for (std::size_t k = n0; k < s.size(); ++k) {
    const AttitudeError a = attitude_error(out.q_eb[k], s.truth->q_eb[k]);
    e.incl_rms_deg += std::pow(rad2deg(a.inclination_rad), 2);
    e.total_rms_deg += std::pow(rad2deg(a.total_rad), 2);
    e.heading_max_deg = std::max(e.heading_max_deg, rad2deg(a.heading_rad));
  }
  const double n = static_cast<double>(s.size() - n0);
  e.incl_rms_deg = std::sqrt(e.incl_rms_deg / n), e.total_rms_deg = std::sqrt(e.total_rms_deg / n);
  return e;
}

FilterOutput run_vqf(const Vqf::Params& p, const ImuSeries& s) {
  Vqf f(p);
  return f.run(s);
}
}  // namespace

TEST(Vqf, IsRegisteredWithPaperDefaults) {
  ASSERT_NE(find_algorithm("vqf"), nullptr);
  const Vqf::Params p = Vqf::param_table().parse({}, "vqf");
  EXPECT_EQ(p.tau_acc, 3.0);
  EXPECT_EQ(p.tau_mag, 9.0);
  EXPECT_TRUE(p.motion_bias && p.rest_bias && p.mag_rejection);
}

TEST(Vqf, StaticInclinationWithin0p5DegAfter20sAndHeadingDriftBelow0p5DegFrom20To60s) {
  // Static start: no field is accepted as the reference (that needs rotation), so after the start-up
  // mean the field counts as disturbed and corrects the heading at half gain (the authors' form); the
  // heading drift is bounded by 0.5 deg, as for a static acceptance test of any 3-D filter.
  for (double fs : {40.0, 285.714}) {
    SignalOptions o = noisy(fs);
    o.gyr_bias_rad_s = Vec3(deg2rad(0.5), deg2rad(0.5), deg2rad(-0.5));
    const ImuSeries s = make_static_series(deg2rad(30.0), deg2rad(-20.0), deg2rad(40.0), o);
    const FilterOutput out = run_vqf({}, s);
    const Errors e = errors(out, s, static_cast<std::size_t>(20.0 * fs));
    EXPECT_LT(e.incl_rms_deg, 0.5) << "fs=" << fs;
    auto heading = [&](std::size_t k) {
      const AttitudeError a = attitude_error(out.q_eb[k], s.truth->q_eb[k]);
      return rad2deg(a.heading_rad);
    };
    const std::size_t n0 = static_cast<std::size_t>(20.0 * fs);
    double lo = 1e9, hi = -1e9;
    for (std::size_t k = n0; k < s.size(); ++k) {
      const Quat qe = out.q_eb[k] * s.truth->q_eb[k].conjugate();
      const double signed_h = rad2deg(2.0 * std::atan2(qe.z(), qe.w()));
      lo = std::min(lo, signed_h), hi = std::max(hi, signed_h);
    }
    std::printf("fs %.3f heading err at 20 s %.3f, at end %.3f, drift range 20-60 s %.3f deg\n", fs, heading(n0),
                heading(s.size() - 1), hi - lo);
    // The offset left by the first seconds (bias not yet estimated, heading from the start-up mean).
    EXPECT_LT(heading(n0), 1.0) << "fs=" << fs;
    EXPECT_LT(hi - lo, 0.5) << "fs=" << fs;
  }
}

TEST(Vqf, BasicVariantStaticWithoutBiasWithin0p5Deg) {
  Vqf::Params p;
  p.motion_bias = p.rest_bias = p.mag_rejection = false;
  const ImuSeries s = make_static_series(deg2rad(-60.0), deg2rad(45.0), deg2rad(-100.0), noisy(100.0));
  const Errors e = errors(run_vqf(p, s), s, 1000);
  EXPECT_LT(e.total_rms_deg, 0.5);
}

TEST(Vqf, RestBiasEstimateWithin0p05DpsAfter30sStatic) {
  SignalOptions o = noisy(100.0);
  o.gyr_bias_rad_s = Vec3(deg2rad(0.8), deg2rad(-0.4), deg2rad(0.6));
  o.duration_s = 30.0;
  const ImuSeries s = make_static_series(deg2rad(10.0), deg2rad(25.0), deg2rad(0.0), o);
  Vqf f({});
  f.reset(s.fs_hz, nullptr);
  for (std::size_t k = 0; k < s.size(); ++k) f.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
  EXPECT_TRUE(f.rest_detected());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rad2deg(f.bias()[i]), rad2deg(o.gyr_bias_rad_s[i]), 0.05) << "axis " << i;
  EXPECT_LT(rad2deg(f.bias_sigma()), 0.1);
}

TEST(Vqf, BiasEstimationOffHasNoBiasEstimate) {
  Vqf::Params p;
  p.motion_bias = p.rest_bias = false;
  SignalOptions o = noisy(100.0);
  o.gyr_bias_rad_s = Vec3(deg2rad(0.8), 0.0, 0.0);
  o.duration_s = 10.0;
  const ImuSeries s = make_static_series(0.0, 0.0, 0.0, o);
  Vqf f(p);
  (void)f.run(s);
  EXPECT_EQ(f.bias().norm(), 0.0);
}

TEST(Vqf, MotionBiasErrorBelow25PercentOfTrueBiasAfter120sSlowRotation) {
  SignalOptions o = noisy(100.0);
  o.gyr_bias_rad_s = Vec3(deg2rad(1.0), deg2rad(-0.7), deg2rad(0.5));
  o.duration_s = 120.0;
  const Vec3 w(0.3, -0.2, 0.25);
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), w, o);
  Vqf f({});
  (void)f.run(s);
  EXPECT_FALSE(f.rest_detected());
  const Vec3 err = f.bias() - o.gyr_bias_rad_s;
  std::printf("bias error %.3f %.3f %.3f deg/s\n", rad2deg(err.x()), rad2deg(err.y()), rad2deg(err.z()));
  // At the default weights (steady-state sd 0.1 deg/s reached only after minutes) the motion estimate
  // converges slowly by design; 120 s remove most of the bias, and a sign error would grow it.
  EXPECT_LT(err.norm(), 0.25 * o.gyr_bias_rad_s.norm());
}

TEST(Vqf, SlowRotationInclinationWithin1DegAndTotalWithin2DegAfter10s) {
  SignalOptions o;
  o.fs_hz = 100.0;
  o.duration_s = 60.0;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), Vec3(0.3, -0.2, 0.25), o);
  for (const char* mode : {"6d", "9d"}) {
    const Vqf::Params p = Vqf::param_table().parse({{"mode", std::string(mode)}}, "vqf");
    const Errors e = errors(run_vqf(p, s), s, 1000);
    EXPECT_LT(e.incl_rms_deg, 1.0) << mode;
    if (std::string(mode) == "9d") {
      EXPECT_LT(e.total_rms_deg, 2.0) << mode;
    }
  }
}

// The field is accepted as the reference only after 5 s of consistent readings while the sensor
// turns faster than 20 deg/s (at rest a local disturbance would look consistent too): 15 s of
// turning at 40 deg/s, then rest; from 40 s to 60 s a 30 uT horizontal disturbance (it changes
// both norm and heading). Both forms reject it; without rejection the heading follows it.
TEST(Vqf, MagneticDisturbanceRejectionKeepsHeadingWithin2Deg) {
  SignalOptions o = noisy(100.0);
  o.duration_s = 80.0;
  const Quat q0 = quat_from_euler_zyx(deg2rad(5.0), deg2rad(-10.0), deg2rad(20.0));
  const Vec3 w(0.0, 0.0, deg2rad(40.0));
  ImuSeries s = make_rotation_series([&](double t) { return q0 * quat_exp(w * std::min(t, 15.0)); },
                                     [&](double t) { return t < 15.0 ? w : Vec3::Zero(); }, o);
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.t_s[k] >= 40.0 && s.t_s[k] < 60.0) s.mag_b[k] += Vec3(30.0, 0.0, 0.0);
  auto heading_max_after_30s = [&](bool rejection, const std::string& form) {
    Vqf::Params p = Vqf::param_table().parse({{"form", form}}, "vqf");
    p.mag_rejection = rejection;
    const FilterOutput out = run_vqf(p, s);
    double m = 0.0;
    for (std::size_t k = 3000; k < s.size(); ++k)
      m = std::max(m, rad2deg(attitude_error(out.q_eb[k], s.truth->q_eb[k]).heading_rad));
    return m;
  };
  for (const char* form : {"authors", "early_rejection"}) {
    const double with = heading_max_after_30s(true, form), without = heading_max_after_30s(false, form);
    std::printf("%s: heading error max after 30 s %.3f deg with rejection, %.3f without\n", form, with, without);
    EXPECT_LT(with, 2.0) << form;
    EXPECT_GT(without, 5.0) << form;  // the disturbance is large enough to matter
  }
}

// The two forms differ in exactly two coefficients (the file comment of vqf.hpp, docs/orientation-references.md).
TEST(Vqf, EarlyRejectionFormDiffersInTheRejectionTimerStartAndAFourTimesSmallerBiasProcessNoise) {
  Vqf::Params early;
  early.form = Vqf::Params::Form::early_rejection;
  const VqfCoefficients a = VqfCoefficients::make(Vqf::Params{}, 0.01), e = VqfCoefficients::make(early, 0.01);
  EXPECT_EQ(a.mag_reject_t0, 60.0);
  EXPECT_EQ(e.mag_reject_t0, 0.0);
  EXPECT_NEAR(a.bias_v, std::pow(deg2rad(0.1), 2) * 0.01 / 100.0, 1e-20);
  EXPECT_NEAR(e.bias_v / a.bias_v, 0.25, 1e-12);  // (0.1 · 0.5 deg/s)² vs (0.1 deg/s)²
  EXPECT_EQ(a.bias_p0, e.bias_p0);
  EXPECT_EQ(a.k_mag, e.k_mag);
}

// A run continued from a saved state (state() / set_state()) equals the uninterrupted run bit for bit
// (up to the sign of q, which our output keeps continuous from sample to sample).
TEST(Vqf, ContinuingFromASavedStateEqualsTheUninterruptedRunBitwise) {
  SignalOptions o = noisy(100.0);
  o.duration_s = 30.0;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), Vec3(0.3, -0.2, 0.25), o);
  Vqf whole({}), first({}), second({});
  const FilterOutput ref = whole.run(s);
  first.reset(s.fs_hz, nullptr), second.reset(s.fs_hz, nullptr);
  const std::size_t half = s.size() / 2;
  for (std::size_t k = 0; k < half; ++k) first.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
  second.set_state(first.state());
  for (std::size_t k = half; k < s.size(); ++k) {
    second.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
    const auto q = second.q_eb().coeffs();
    ASSERT_TRUE(q == ref.q_eb[k].coeffs() || q == -ref.q_eb[k].coeffs()) << "sample " << k;
  }
  second.reset_state();
  EXPECT_EQ(second.state().gyr_quat.coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(second.state().mag_reject_t, 60.0);
  EXPECT_NEAR(rad2deg(second.bias_sigma()), 0.5, 1e-12);  // bias_sigma_init
}

// Parameter sets that differ only in the heading parameters share one inclination pass
// (Vqf::shared_inputs): a run given the pass equals the plain run bit for bit, outputs, bias and
// heading state alike, on a rotation with a magnetic disturbance (rejection, acceptance of a new
// field, the rejection timer), for both forms.
TEST(Vqf, RunFromASharedInclinationPassEqualsThePlainRunBitwise) {
  SignalOptions o = noisy(100.0);
  o.duration_s = 90.0;
  const Quat q0 = quat_from_euler_zyx(deg2rad(5.0), deg2rad(-10.0), deg2rad(20.0));
  const Vec3 w(0.1, -0.2, deg2rad(40.0));
  ImuSeries s = make_rotation_series([&](double t) { return q0 * quat_exp(w * std::min(t, 50.0)); },
                                     [&](double t) { return t < 50.0 ? w : Vec3::Zero(); }, o);
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.t_s[k] >= 20.0 && s.t_s[k] < 45.0) s.mag_b[k] += Vec3(30.0, -10.0, 0.0);
  std::size_t shared = 0;
  for (const char* form : {"authors", "early_rejection"})
    for (const double tau_acc : {0.5, 3.0}) {
      Vqf::Params base = Vqf::param_table().parse({{"form", std::string(form)}}, "vqf");
      base.tau_acc = tau_acc;
      const ImuSeries& in = s;
      Vqf first(base);
      const auto inputs = first.shared_inputs();
      ASSERT_EQ(inputs.size(), 1u);
      const auto pass = inputs.front().compute(in);
      for (const double tau_mag : {1.0, 9.0, 40.0})
        for (const double max_reject : {5.0, 60.0}) {
          Vqf::Params p = base;
          p.tau_mag = tau_mag, p.mag_max_rejection_time = max_reject, p.mag_new_time = 10.0;
          Vqf plain(p), from_pass(p);
          auto mine = from_pass.shared_inputs();
          ASSERT_EQ(mine.front().key, inputs.front().key) << "the heading parameters are not in the key";
          mine.front().use(pass);
          const FilterOutput a = plain.run(in), b = from_pass.run(in);
          ASSERT_EQ(a.q_eb.size(), b.q_eb.size());
          for (std::size_t k = 0; k < a.q_eb.size(); ++k)
            ASSERT_EQ(a.q_eb[k].coeffs(), b.q_eb[k].coeffs()) << form << " tau_mag " << tau_mag << " sample " << k;
          EXPECT_EQ(a.angle_rad, b.angle_rad);
          EXPECT_EQ(plain.internals(), from_pass.internals());
          EXPECT_EQ(plain.state().bias_p, from_pass.state().bias_p);
          EXPECT_EQ(plain.state().mag_candidate_t, from_pass.state().mag_candidate_t);
          ++shared;
        }
    }
  EXPECT_EQ(shared, 24u);
  Vqf::Params other;
  other.tau_acc = 0.5;
  EXPECT_NE(Vqf(other).shared_inputs().front().key, Vqf({}).shared_inputs().front().key);
  other = {};
  other.mode = SensorMode::six_d;
  EXPECT_TRUE(Vqf(other).shared_inputs().empty());  // nothing to share without a heading step
}

// The typed internals are the authors' getters, and what diagnostics() lists (in deg and deg/s).
TEST(Vqf, TypedInternalsAgreeWithTheNameValueView) {
  SignalOptions o = noisy(100.0);
  o.gyr_bias_rad_s = Vec3(deg2rad(0.8), deg2rad(-0.4), deg2rad(0.6));
  o.duration_s = 30.0;
  const ImuSeries s = make_static_series(0.2, -0.1, 0.5, o);
  Vqf f({});
  f.run(s);
  const Vqf::Internals in = f.internals();
  EXPECT_LT(rad2deg((in.bias - o.gyr_bias_rad_s).cwiseAbs().maxCoeff()), 0.05);
  EXPECT_EQ(in.bias, f.state().bias);
  EXPECT_EQ(in.bias_sigma, f.bias_sigma());
  EXPECT_TRUE(in.rest);  // 30 s at rest
  EXPECT_EQ(in.mag_disturbed, f.state().mag_dist_detected);
  EXPECT_EQ(in.heading_offset, f.state().delta);
  expect_diagnostics(f, {{"bias_x_dps", rad2deg(in.bias.x())},
                         {"bias_y_dps", rad2deg(in.bias.y())},
                         {"bias_z_dps", rad2deg(in.bias.z())},
                         {"bias_sigma_dps", rad2deg(in.bias_sigma)},
                         {"rest", in.rest},
                         {"mag_disturbed", in.mag_disturbed},
                         {"heading_offset_deg", rad2deg(in.heading_offset)}});
}
