// Property tests of docs/synth.md#property-tests (fixed seeds; "test N" below is its item N).
// Tolerances are named in the test names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "algorithms/core/quaternion.hpp"
#include "synth/motion.hpp"
#include "synth/rng.hpp"
#include "synth/synth_csv.hpp"
#include "synth_test_util.hpp"

namespace imubench::synth {
namespace {

using test::scenario_from;

std::string src(const std::string& scen, const std::string& preset, const std::string& extra_source = "",
                const std::string& tables = "") {
  return "[source]\nkind = \"synth\"\nscenario = \"" + scen + "\"\npreset = \"" + preset + "\"\n" + extra_source + "\n" + tables;
}

std::string csv_of(const SynthResult& r) {
  std::ostringstream os;
  write_synth_csv(os, r);
  return os.str();
}

Quat qdot(const Quat& q, const Vec3& w) {
  const Quat p = q * Quat(0.0, w.x(), w.y(), w.z());
  return Quat(0.5 * p.w(), 0.5 * p.x(), 0.5 * p.y(), 0.5 * p.z());
}
Quat axpy(const Quat& q, double h, const Quat& d) {
  return Quat(q.w() + h * d.w(), q.x() + h * d.x(), q.y() + h * d.y(), q.z() + h * d.z());
}

// Test 1: RK4 on the analytic omega_b(t), step 1e-4 s over 10 s, stays within 1e-9 rad of q_eb(t);
// omega_b equals the central difference of q_eb (h = 1e-6 s) within 1e-6 rad/s.
void check_attitude(const std::string& scen, const std::string& tables, double t_start) {
  const Scenario s = scenario_from(src(scen, "ideal", "", tables));
  const SynthResult r = s.generate(derive(7, 3), derive(7, 0));
  const Trajectory& tr = *r.trajectory;
  const double h = 1e-4;
  Quat q = tr.q_eb(t_start);
  double max_err = 0.0, max_moved = 0.0;
  const int steps = 100000;
  for (int i = 0; i < steps; ++i) {
    const double t = t_start + i * h;
    const Quat k1 = qdot(q, tr.omega_b(t));
    const Quat k2 = qdot(axpy(q, h / 2, k1), tr.omega_b(t + h / 2));
    const Quat k3 = qdot(axpy(q, h / 2, k2), tr.omega_b(t + h / 2));
    const Quat k4 = qdot(axpy(q, h, k3), tr.omega_b(t + h));
    q = Quat(q.w() + h / 6 * (k1.w() + 2 * k2.w() + 2 * k3.w() + k4.w()), q.x() + h / 6 * (k1.x() + 2 * k2.x() + 2 * k3.x() + k4.x()),
             q.y() + h / 6 * (k1.y() + 2 * k2.y() + 2 * k3.y() + k4.y()), q.z() + h / 6 * (k1.z() + 2 * k2.z() + 2 * k3.z() + k4.z()));
    q.normalize();
    if ((i + 1) % 250 == 0) {  // every 40-Hz sample instant
      max_err = std::max(max_err, quat_angle_between(q, tr.q_eb(t + h)));
      max_moved = std::max(max_moved, quat_angle_between(tr.q_eb(t_start), tr.q_eb(t + h)));
    }
  }
  EXPECT_LE(max_err, 1e-9) << scen;
  EXPECT_GT(max_moved, 0.05) << scen << ": the window must contain motion";
  double max_w = 0.0;
  for (double t = t_start; t < t_start + 10.0; t += 0.0137) {
    const double hd = 1e-6;
    const Quat qa = tr.q_eb(t - hd), qb = tr.q_eb(t + hd);
    const Vec3 w_fd = quat_log(qa.conjugate() * qb) / (2 * hd);
    max_w = std::max(max_w, (w_fd - tr.omega_b(t)).norm());
  }
  EXPECT_LE(max_w, 1e-6) << scen;
}

TEST(SynthAttitude, Rk4OfOmegaMatchesAttitudeTo1e9AllScenarios) {
  check_attitude("limb_pitch", "[synth.limb_pitch]\nintensity = \"mixed\"\n", 0.0);
  check_attitude("daily_activity", "[synth.daily_activity]\nfirst_rest_s = 4.0\n", 3.0);
  const std::string vary = "gait_cadence_cv = 0.05\ngait_amp_cv = 0.1\nbout_drift = 0.3\ntransition_prob = 0.5\n";
  check_attitude("daily_activity", "[synth.daily_activity]\nfirst_rest_s = 4.0\n" + vary, 3.0);
  check_attitude("daily_activity",
                 "[synth.daily_activity]\nfirst_rest_s = 4.0\nplacement = \"foot\"\nfoot_walk_stance = 0.6\n"
                 "foot_run_stance = 0.35\nweights = { walk = 0.5, run = 0.5 }\n" +
                     vary,
                 3.0);
  check_attitude("limb_pitch", "[synth.limb_pitch]\nintensity = \"mixed\"\nhigh_acc_rms_dps2 = 900.0\nlow_rate_rms_dps = 20.0\n", 0.0);
  check_attitude("random_rotation_3d", "[synth.random_rotation_3d]\nspeed = \"fast\"\nbreaks = true\n", 0.0);
  check_attitude("calib_six_position", "[synth.calib_six_position]\nlead_rest_s = 1.0\nsets = 1\n", 0.0);
  check_attitude("calib_random_static", "[synth.calib_random_static]\nlead_rest_s = 1.0\nsets = 1\n", 0.0);
  check_attitude("calib_sphere", "[synth.calib_sphere]\nlead_rest_s = 1.0\nsets = 1\n", 0.0);
  check_attitude("calib_gyro_rotations", "[synth.calib_gyro_rotations]\nlead_rest_s = 1.0\nsets = 1\nmode = \"all\"\n", 0.0);
}

TEST(SynthAttitude, LimbAngleRateAndAccelerationAreExactDerivativesTo1e6) {
  const Scenario s = scenario_from(src("limb_pitch", "ideal", "", "[synth.limb_pitch]\nintensity = \"mixed\"\n"));
  const SynthResult r = s.generate(11, 1);
  const ImuSeries& x = r.series;
  const Truth& T = *x.truth;
  const double g = T.earth.gravity_m_s2, rad = 0.25;
  // θ̇ from a central difference of θ on the analytic trajectory; θ̈ from the tangential acc.
  const Trajectory& tr = *r.trajectory;
  double max_rate = 0, max_f = 0;
  for (std::size_t k = 0; k < x.size(); k += 7) {
    const double t = x.t_s[k], hd = 1e-5;
    const Quat qa = tr.q_eb(t - hd), qb = tr.q_eb(t + hd);
    const double rate_fd = quat_log(qa.conjugate() * qb).y() / (2 * hd);
    max_rate = std::max(max_rate, std::fabs(rate_fd - T.angle_rate_rad_s[k]));
    const double th = T.angle_rad[k], rd = T.angle_rate_rad_s[k];
    const double rdd = (tr.omega_b(t + hd).y() - tr.omega_b(t - hd).y()) / (2 * hd);
    const Vec3 f = Vec3(-g * std::sin(th) - rad * rdd, 0.0, g * std::cos(th) + rad * rd * rd);
    max_f = std::max(max_f, (f - T.f_b[k]).norm());
  }
  EXPECT_LE(max_rate, 1e-6);
  EXPECT_LE(max_f, 1e-4);  // θ̈ by finite difference of the rate (h = 1e-5 s)
}

// Test 2
TEST(SynthGravity, RestSpecificForceIsGravityTo1e12AndModelInverts) {
  for (const char* scen : {"daily_activity", "calib_six_position", "random_rotation_3d"}) {
    const Scenario s = scenario_from(src(scen, "ideal", "", "[synth.random_rotation_3d]\nbreaks = true\n"));
    const ImuSeries x = s.generate(5, 5).series;
    const Truth& T = *x.truth;
    std::size_t n_rest = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (T.active[k]) continue;
      ++n_rest;
      const Vec3 expect = T.q_eb[k].conjugate() * Vec3(0, 0, T.earth.gravity_m_s2);
      ASSERT_LE((T.f_b[k] - expect).norm(), 1e-12 * T.earth.gravity_m_s2) << scen << " k=" << k;
      ASSERT_NEAR(T.f_b[k].norm() / T.earth.gravity_m_s2, 1.0, 1e-12);
      ASSERT_LE((x.acc_b[k] - T.f_b[k]).norm(), 1e-12 * T.earth.gravity_m_s2);
    }
    EXPECT_GT(n_rest, 10u) << scen;
  }
  // A drawn model with noise off: acc = S T M f_b + b0, and invert() returns f_b.
  const Scenario s = scenario_from(src("daily_activity", "ideal", "",
                                       "[synth.sensor.acc]\nscale_err = 0.03\nnonorth_deg = 1.0\nmisalign_deg = 2.0\nacc_bias0_m_s2 = 0.5\n"));
  const ImuSeries x = s.generate(9, 9).series;
  const Truth& T = *x.truth;
  double e_fwd = 0, e_inv = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    e_fwd = std::max(e_fwd, (T.acc.apply(T.f_b[k]) - x.acc_b[k]).norm());
    e_inv = std::max(e_inv, (T.acc.invert(x.acc_b[k]) - T.f_b[k]).norm());
  }
  EXPECT_LE(e_fwd, 1e-12 * 30);
  EXPECT_LE(e_inv, 1e-12 * 30);
  SensorModel::Parts parts;
  ASSERT_TRUE(T.acc.parts(parts).is_ok());
  const SensorModel back = SensorModel::from_parameters(parts.s, parts.alpha, parts.beta, parts.gamma, parts.phi, parts.theta,
                                                        parts.psi, T.acc.b);
  EXPECT_LE((back.A - T.acc.A).norm(), 1e-12);
  EXPECT_GT((T.acc.A - Mat3::Identity()).norm(), 1e-3);  // the model really is drawn
  const SensorModel again = SensorModel::from_affine(T.acc.A, T.acc.b);
  EXPECT_LE((again.A - T.acc.A).norm(), 1e-12);
  EXPECT_LE((again.b - T.acc.b).norm(), 1e-12);
}

// Test 3
TEST(SynthNoise, WhiteNoiseSdWithinHalfPercentAt1e6Samples) {
  // 1e6 static samples at 1 kHz (limb_pitch with zero amplitude), gyro density 0.01 dps/√Hz.
  const Scenario s = scenario_from(src("limb_pitch", "ideal", "fs_hz = 1000.0\nduration_s = 1000.0\n",
                                       "[synth.limb_pitch]\nlow_amp_deg = 0.0\n[synth.sensor.gyr]\ngyr_noise_density_dps_rthz = 0.01\n"
                                       "[synth.sensor.acc]\nacc_noise_sd_mg = 0.0\n"));
  const ImuSeries x = s.generate(123, 1).series;
  const std::size_t N = x.size();
  ASSERT_EQ(N, 1000000u);
  const double sigma = 0.01 * kDegToRad * std::sqrt(1000.0);
  for (int i = 0; i < 3; ++i) {
    double m = 0;
    for (std::size_t k = 0; k < N; ++k) m += x.gyr_b[k][i] - x.truth->omega_b[k][i];
    m /= double(N);
    double v = 0, m4 = 0, lag = 0;
    for (std::size_t k = 0; k < N; ++k) {
      const double d = x.gyr_b[k][i] - x.truth->omega_b[k][i] - m;
      v += d * d;
      m4 += d * d * d * d;
      if (k + 1 < N) lag += d * (x.gyr_b[k + 1][i] - x.truth->omega_b[k + 1][i] - m);
    }
    v /= double(N);
    m4 /= double(N);
    EXPECT_NEAR(std::sqrt(v) / sigma, 1.0, 0.005) << "axis " << i;
    EXPECT_LT(std::fabs(m), 5.0 * sigma / std::sqrt(double(N)));
    EXPECT_LT(std::fabs(lag / double(N) / v), 5.0 / std::sqrt(double(N)));
    EXPECT_NEAR(m4 / (v * v), 3.0, 0.05);
    std::vector<double> z(N);
    for (std::size_t k = 0; k < N; ++k) z[k] = (x.gyr_b[k][i] - x.truth->omega_b[k][i]) / sigma;
    std::sort(z.begin(), z.end());
    double ks = 0;
    for (std::size_t k = 0; k < N; k += 1) {
      const double F = 0.5 * std::erfc(-z[k] / std::sqrt(2.0));
      ks = std::max({ks, std::fabs(F - double(k) / double(N)), std::fabs(F - double(k + 1) / double(N))});
    }
    EXPECT_LT(ks, 1.63 / std::sqrt(double(N)));
  }
}

TEST(SynthNoise, RandomWalkVarianceWithin3SigmaOver2000Trials) {
  const double K = 0.02 * kDegToRad, Tdur = 10.0;
  const Scenario s = scenario_from(src("limb_pitch", "ideal", "duration_s = 10.0\n",
                                       "[synth.limb_pitch]\nlow_amp_deg = 0.0\n[synth.sensor.gyr]\ngyr_bias_rw_dps_rts = 0.02\n"));
  const int M = 2000;
  double v = 0;
  for (int m = 0; m < M; ++m) {
    const ImuSeries x = s.generate(derive(derive(77, 0), std::uint64_t(m)), derive(77, 0)).series;
    const double d = x.truth->bias_gyr.back().x() - x.truth->bias_gyr.front().x();
    v += d * d;
  }
  v /= M;
  const double expect = K * K * (Tdur - 1.0 / 40.0);  // N-1 steps of dt
  EXPECT_NEAR(v / expect, 1.0, 3.0 * std::sqrt(2.0 / M));
}

TEST(SynthNoise, GaussMarkovSdWithin3PercentAndLagTauAutocorrWithin003) {
  const Scenario s = scenario_from(src("limb_pitch", "ideal", "fs_hz = 20.0\nduration_s = 1000.0\n",
                                       "[synth.limb_pitch]\nlow_amp_deg = 0.0\n[synth.sensor.gyr]\ngyr_bias_inst_dps = 0.1\n"
                                       "gyr_bias_tau_s = 2.0\n"));
  const double sb = 0.1 * kDegToRad;
  double v = 0, c = 0;
  std::size_t n = 0, nc = 0;
  const std::size_t lag = 40;  // τ = 2 s at 20 Hz
  for (int m = 0; m < 20; ++m) {
    const ImuSeries x = s.generate(derive(5, std::uint64_t(m)), 5).series;
    const auto& b = x.truth->bias_gyr;
    for (std::size_t k = 0; k < b.size(); ++k) {
      v += b[k].y() * b[k].y();
      ++n;
      if (k + lag < b.size()) {
        c += b[k].y() * b[k + lag].y();
        ++nc;
      }
    }
  }
  v /= double(n);
  c /= double(nc);
  EXPECT_NEAR(std::sqrt(v) / sb, 1.0, 0.03);
  EXPECT_NEAR(c / v, std::exp(-1.0), 0.03);
}

// Test 4
TEST(SynthLabels, RestIsExactlyStillAndBoutsMoveOver100Signals) {
  const Scenario s = scenario_from(src("daily_activity", "ideal"));
  for (int trial = 0; trial < 100; ++trial) {
    const ImuSeries x = s.generate(derive(derive(1, 0), std::uint64_t(trial)), derive(1, 0)).series;
    const Truth& T = *x.truth;
    std::size_t first_active = x.size();
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!T.active[k]) {
        ASSERT_EQ(T.omega_b[k], Vec3::Zero()) << "trial " << trial << " k " << k;
        ASSERT_EQ(T.acc_lin_e[k], Vec3::Zero()) << "trial " << trial << " k " << k;
      } else if (first_active == x.size()) {
        first_active = k;
      }
    }
    EXPECT_GE(double(first_active) / x.fs_hz, 5.0) << "first rest >= first_rest_s[0]";
    bool any_bout = false;
    for (const Segment& g : T.segments) {
      if (g.activity == Activity::rest) continue;
      // Central part of the bout's moving samples.
      std::vector<std::size_t> idx;
      for (std::size_t k = g.start; k < g.end; ++k)
        if (T.active[k]) idx.push_back(k);
      if (idx.size() < 20) continue;
      any_bout = true;
      double w2 = 0, a2 = 0;
      const std::size_t lo = idx.size() / 5, hi = idx.size() - idx.size() / 5;
      for (std::size_t i = lo; i < hi; ++i) {
        w2 += T.omega_b[idx[i]].squaredNorm();
        a2 += T.acc_lin_e[idx[i]].squaredNorm();
      }
      const double n = double(hi - lo);
      EXPECT_TRUE(std::sqrt(w2 / n) > 0.05 || std::sqrt(a2 / n) > 0.1)
          << "trial " << trial << " bout " << activity_name(g.activity) << " at " << g.start;
    }
    EXPECT_TRUE(any_bout) << "trial " << trial;
  }
}

TEST(SynthLabels, MixedLimbHighSegmentsAreFasterIn50Of50) {
  const Scenario s = scenario_from(src("limb_pitch", "thesis_white", "", "[synth.limb_pitch]\nintensity = \"mixed\"\n"));
  for (int trial = 0; trial < 50; ++trial) {
    const ImuSeries x = s.generate(derive(derive(2, 0), std::uint64_t(trial)), derive(2, 0)).series;
    const Truth& T = *x.truth;
    double r1 = 0, r0 = 0;
    std::size_t n1 = 0, n0 = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!T.active[k]) continue;
      (T.intensity[k] ? r1 : r0) += T.angle_rate_rad_s[k] * T.angle_rate_rad_s[k];
      ++(T.intensity[k] ? n1 : n0);
    }
    ASSERT_GT(n1, 0u);
    ASSERT_GT(n0, 0u);
    EXPECT_GT(r1 / double(n1), r0 / double(n0)) << "trial " << trial;
  }
}

// Test 5
TEST(SynthDeterminism, SameSeedSameBytesAndChunkSizesAgree) {
  const Scenario s = scenario_from(src("daily_activity", "mems16", "",
                                       "[synth.sensor.mag]\nmag_dist_rate_per_min = 3.0\n[synth.timing]\njitter_s = 0.002\n"
                                       "drop_prob = 0.01\ndrop_burst_mean = 3.0\n"));
  const std::string a = csv_of(s.generate(42, 1));
  EXPECT_EQ(a, csv_of(s.generate(42, 1)));
  for (std::size_t chunk : {std::size_t(1), std::size_t(7), std::size_t(65536)}) EXPECT_EQ(a, csv_of(s.generate_chunked(42, 1, chunk)));
  EXPECT_NE(a, csv_of(s.generate(43, 1)));
}

TEST(SynthDeterminism, SixtyFourTrialsIdenticalOnOneAndEightThreads) {
  const Scenario s = scenario_from(src("limb_pitch", "wagyromag", "output_units = \"counts\"\n"));
  auto run = [&](int threads) {
    std::vector<std::string> out(64);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        for (int i = t; i < 64; i += threads) out[std::size_t(i)] = csv_of(s.generate(derive(derive(3, 0), std::uint64_t(i)), derive(3, 0)));
      });
    for (auto& th : pool) th.join();
    return out;
  };
  EXPECT_EQ(run(1), run(8));
}

TEST(SynthDeterminism, AnotherSeedChangesEveryNoiseChannelAndDisturbancesLeaveNoiseAlone) {
  const std::string tables = "[synth.sensor.mag]\nmag_noise_sd_ut = 0.3\n";
  const Scenario s = scenario_from(src("random_rotation_3d", "thesis_white", "", tables));
  const ImuSeries a = s.generate(100, 1).series, b = s.generate(101, 1).series;
  for (std::size_t k = 0; k < a.size(); k += 50)
    for (int i = 0; i < 3; ++i) {
      EXPECT_NE(a.acc_b[k][i] - a.truth->f_b[k][i], b.acc_b[k][i] - b.truth->f_b[k][i]);
      EXPECT_NE(a.gyr_b[k][i] - a.truth->omega_b[k][i], b.gyr_b[k][i] - b.truth->omega_b[k][i]);
      EXPECT_NE(a.mag_b[k][i] - a.truth->m_b[k][i], b.mag_b[k][i] - b.truth->m_b[k][i]);
    }
  const Scenario d = scenario_from(src("random_rotation_3d", "thesis_white", "", tables + "mag_dist_rate_per_min = 4.0\n"));
  const ImuSeries c = d.generate(100, 1).series;
  std::size_t disturbed = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.acc_b[k], c.acc_b[k]);
    EXPECT_EQ(a.gyr_b[k], c.gyr_b[k]);
    for (int i = 0; i < 3; ++i)  // the same noise draw rides on the disturbed field
      EXPECT_NEAR(a.mag_b[k][i] - a.truth->m_b[k][i], c.mag_b[k][i] - c.truth->m_b[k][i], 1e-9);
    disturbed += c.truth->mag_disturbed[k];
  }
  EXPECT_GT(disturbed, 0u);
}

// Test 6
void expect_equal(const ImuSeries& a, const ImuSeries& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.fs_hz, b.fs_hz);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.t_s, b.t_s);
  EXPECT_EQ(a.acc_b, b.acc_b);
  EXPECT_EQ(a.gyr_b, b.gyr_b);
  EXPECT_EQ(a.mag_b, b.mag_b);
  EXPECT_EQ(a.temp_c, b.temp_c);
  EXPECT_EQ(a.label, b.label);
  const Truth &s = *a.truth, &t = *b.truth;
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(s.q_eb[k].coeffs(), t.q_eb[k].coeffs());
  EXPECT_EQ(s.omega_b, t.omega_b);
  EXPECT_EQ(s.f_b, t.f_b);
  EXPECT_EQ(s.m_b, t.m_b);
  EXPECT_EQ(s.acc_lin_e, t.acc_lin_e);
  EXPECT_EQ(s.angle_rad, t.angle_rad);
  EXPECT_EQ(s.angle_rate_rad_s, t.angle_rate_rad_s);
  EXPECT_EQ(s.active, t.active);
  EXPECT_EQ(s.intensity, t.intensity);
  EXPECT_EQ(s.activity, t.activity);
  EXPECT_EQ(s.mag_disturbed, t.mag_disturbed);
  EXPECT_EQ(s.saturated, t.saturated);
  EXPECT_EQ(s.bias_acc, t.bias_acc);
  EXPECT_EQ(s.bias_gyr, t.bias_gyr);
  EXPECT_EQ(s.bias_mag, t.bias_mag);
  EXPECT_EQ(s.temp_true_c, t.temp_true_c);
  EXPECT_EQ(s.acc.A, t.acc.A);
  EXPECT_EQ(s.gyr.b, t.gyr.b);
  EXPECT_EQ(s.mag.A, t.mag.A);
  EXPECT_EQ(s.iron.hard_h_ut, t.iron.hard_h_ut);
  EXPECT_EQ(s.data_seed, t.data_seed);
  ASSERT_EQ(s.segments.size(), t.segments.size());
  ASSERT_EQ(s.poses.size(), t.poses.size());
  for (std::size_t i = 0; i < s.poses.size(); ++i) {
    EXPECT_EQ(s.poses[i].start, t.poses[i].start);
    EXPECT_EQ(s.poses[i].label, t.poses[i].label);
    EXPECT_EQ(s.poses[i].g_b, t.poses[i].g_b);
  }
  ASSERT_EQ(s.turns.size(), t.turns.size());
  for (std::size_t i = 0; i < s.turns.size(); ++i) EXPECT_EQ(s.turns[i].angle_rad, t.turns[i].angle_rad);
}

TEST(SynthCsv, RoundTripIsBitExactForEveryScenario) {
  const auto dir = std::filesystem::temp_directory_path() / "imubench_synth_csv_test";
  std::filesystem::create_directories(dir);
  for (const char* scen : {"daily_activity", "limb_pitch", "random_rotation_3d", "calib_six_position", "calib_gyro_rotations"}) {
    const Scenario s = scenario_from(src(scen, "wagyromag", "", "[synth.timing]\ndrop_prob = 0.01\n[synth." + std::string(scen) +
                                                                     "]\n" + (std::string(scen).rfind("calib", 0) == 0 ? "sets = 2\n" : "")));
    const SynthResult r = s.generate(2024, 1);
    const auto path = dir / (std::string(scen) + ".csv");
    {
      std::ofstream f(path, std::ios::binary);
      write_synth_csv(f, r);
      std::ofstream j(dir / (std::string(scen) + ".json"));
      write_synth_sidecar(j, r, s, 2024, 1);
    }
    const auto sets = read_synth_csv_sets(path.string());
    if (r.sets.empty()) {
      ASSERT_EQ(sets.size(), 1u);
      expect_equal(r.series, sets[0]);
    } else {
      ASSERT_EQ(sets.size(), r.sets.size());
      for (std::size_t k = 0; k < sets.size(); ++k) expect_equal(r.sets[k], sets[k]);
    }
  }
  std::filesystem::remove_all(dir);
}

// Test 7
TEST(SynthScenario, SixPositionMeansAreGravityAlongEachAxisWithinPlacement) {
  const Scenario s = scenario_from(src("calib_six_position", "ideal"));
  const SynthResult r = s.generate(8, 8);
  ASSERT_EQ(r.sets.size(), 5u);
  const char* names[6] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  for (const ImuSeries& x : r.sets) {
    const Truth& T = *x.truth;
    ASSERT_EQ(T.poses.size(), 6u);
    ASSERT_EQ(T.turns.size(), 3u);
    for (int i = 0; i < 6; ++i) {
      const Pose& p = T.poses[std::size_t(i)];
      EXPECT_EQ(p.label, names[i]);
      Vec3 m = Vec3::Zero();
      for (std::size_t k = p.start; k < p.end; ++k) {
        m += x.acc_b[k];
        EXPECT_EQ(x.label[k], names[i]);
      }
      m /= double(p.end - p.start);
      EXPECT_LE((m - p.g_b).norm(), 1e-12 * 10);
      Vec3 e = Vec3::Zero();
      e[i / 2] = i % 2 == 0 ? 1.0 : -1.0;
      // Placement error |N(0, 1 deg)|: within 5 degrees of the nominal axis.
      EXPECT_GT(m.normalized().dot(e), std::cos(5.0 * kDegToRad)) << names[i];
    }
  }
}

TEST(SynthScenario, SphereHolesHoldNoSampleAndFullSphereCoversIcosahedronCaps) {
  const Scenario h = scenario_from(src("calib_sphere", "ideal", "",
                                       "[synth.calib_sphere]\nsets = 1\nholes = [{centre_deg = [60.0, 30.0], half_angle_deg = 25.0}]\n"
                                       "random_holes = 2\nhole_ref = \"acc\"\n"));
  const ImuSeries xh = h.generate(4, 4).series;
  const Vec3 c(std::sin(60 * kDegToRad) * std::cos(30 * kDegToRad), std::sin(60 * kDegToRad) * std::sin(30 * kDegToRad),
               std::cos(60 * kDegToRad));
  for (std::size_t k = 0; k < xh.size(); ++k) ASSERT_LT(xh.truth->f_b[k].normalized().dot(c), std::cos(25 * kDegToRad));
  const Scenario s = scenario_from(src("calib_sphere", "ideal", "", "[synth.calib_sphere]\nsets = 1\n"));
  const ImuSeries x = s.generate(4, 4).series;
  EXPECT_GT(x.size(), xh.size());
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> ico;
  for (double a : {-1.0, 1.0})
    for (double b : {-p, p}) {
      ico.push_back(Vec3(0, a, b).normalized());
      ico.push_back(Vec3(a, b, 0).normalized());
      ico.push_back(Vec3(b, 0, a).normalized());
    }
  for (int which = 0; which < 2; ++which)
    for (const Vec3& v : ico) {
      std::size_t n = 0;
      for (std::size_t k = 0; k < x.size(); ++k) {
        const Vec3 d = (which == 0 ? x.truth->f_b[k] : x.truth->m_b[k]).normalized();
        if (d.dot(v) >= std::cos(30 * kDegToRad)) ++n;
      }
      EXPECT_GE(double(n) / double(x.size()), 0.02) << (which == 0 ? "g" : "m") << " cap " << v.transpose();
    }
}

TEST(SynthScenario, GyroTurnIntegralsEqualCommandedAngleTo1e9) {
  const Scenario s = scenario_from(src("calib_gyro_rotations", "ideal", "", "[synth.calib_gyro_rotations]\nmode = \"all\"\nsets = 1\n"));
  const SynthResult r = s.generate(6, 6);
  const Trajectory& tr = *r.trajectory;
  const Truth& T = *r.series.truth;
  ASSERT_GT(T.turns.size(), 12u);
  const double fs = r.series.fs_hz;
  for (const Turn& t : T.turns) {
    // The turn spans the samples; integrate the analytic rate with Simpson over a fine grid.
    const double a = double(t.start) / fs - 1.0 / fs, b = double(t.end) / fs + 1.0 / fs;
    const int n = 20000;
    const double hh = (b - a) / n;
    double I = 0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      I += w * tr.omega_b(a + i * hh).dot(t.axis_b);
    }
    I *= hh / 3;
    EXPECT_NEAR(I, t.angle_rad, 1e-9) << t.label;
    EXPECT_EQ(t.told_rad, t.angle_rad);
  }
}

TEST(SynthScenario, QuantizedCountsAreIntegersInRangeAndSaturationIsExact) {
  const Scenario s = scenario_from(src("daily_activity", "wagyromag", "output_units = \"counts\"\nduration_s = 120.0\n",
                                       "[synth.daily_activity]\nweights = {jump = 1.0, run = 1.0}\n"
                                       "[synth.sensor.acc]\nacc_noise_sd_mg = 0.0\n[synth.sensor.gyr]\ngyr_noise_sd_dps = 0.0\n"
                                       "[synth.sensor.mag]\nmag_noise_sd_ut = 0.0\n"));
  std::size_t n_sat = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const ImuSeries x = s.generate(derive(9, std::uint64_t(trial)), 9).series;
    const Truth& T = *x.truth;
    const Vec3 gain_acc(4.609551678867587, 4.507983073350209, 4.458488883039266), zero_acc(805.5, 804.5, 809.0);
    for (std::size_t k = 0; k < x.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        for (const Vec3* y : {&x.acc_b[k], &x.gyr_b[k]}) {
          ASSERT_EQ((*y)[i], std::floor((*y)[i]));
          ASSERT_GE((*y)[i], 0.0);
          ASSERT_LE((*y)[i], 1023.0);
        }
        ASSERT_EQ(x.mag_b[k][i], std::floor(x.mag_b[k][i]));
        ASSERT_GE(x.mag_b[k][i], -2048.0);
        ASSERT_LE(x.mag_b[k][i], 2047.0);
      }
      // y_phys in counts = A u + bias(t); saturation where |y_phys - zero| / gain > range.
      bool over = false;
      const Vec3 ya = T.acc.A * T.f_b[k] + T.bias_acc[k], yg = T.gyr.A * T.omega_b[k] + T.bias_gyr[k];
      const Vec3 ym = T.mag.A * T.m_b[k] + T.bias_mag[k];
      const Vec3 gain_gyr = Vec3(0.0808097044502288, 0.0781311725956602, 0.20198038137372784) * kRadToDeg;
      const Vec3 zero_gyr(765.0, 765.0, 383.0);
      const Vec3 gain_mag = Vec3(1205.9220749711233, 1370.9553014631679, 1183.7110369792977) / 100.0;
      for (int i = 0; i < 3; ++i) {
        over = over || std::fabs((ya[i] - zero_acc[i]) / gain_acc[i]) > 3.0 * kStandardGravity;
        over = over || std::fabs((yg[i] - zero_gyr[i]) / gain_gyr[i]) > 2000.0 * kDegToRad;
        over = over || std::fabs(ym[i] / gain_mag[i]) > 400.0;
      }
      ASSERT_EQ(bool(T.saturated[k]), over) << "k " << k;
      n_sat += T.saturated[k];
    }
  }
  EXPECT_GT(n_sat, 0u) << "jumps and runs must reach the +-3 g range at times";
}

}  // namespace
}  // namespace imubench::synth

namespace imubench::synth {
namespace {

TEST(SynthNoise, SnrDbSetsWhiteSdPerAxisTo5Percent) {
  const Scenario s = test::scenario_from(
      "[source]\nscenario = \"daily_activity\"\npreset = \"ideal\"\nduration_s = 600.0\n[synth.daily_activity]\nsnr_db = 10.0\nn_bouts_max = 40\n");
  const ImuSeries x = s.generate(31, 1).series;
  const Truth& T = *x.truth;
  for (int i = 0; i < 3; ++i) {
    double rest_mean = 0, n_rest = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (!T.active[k]) rest_mean += T.omega_b[k][i], ++n_rest;
    rest_mean /= n_rest;
    double sig2 = 0, noise2 = 0, n_act = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      noise2 += std::pow(x.gyr_b[k][i] - T.omega_b[k][i], 2);
      if (T.active[k]) sig2 += std::pow(T.omega_b[k][i] - rest_mean, 2), ++n_act;
    }
    const double snr = 20.0 * std::log10(std::sqrt(sig2 / n_act) / std::sqrt(noise2 / double(x.size())));
    EXPECT_NEAR(snr, 10.0, 20.0 * std::log10(1.05)) << "gyr axis " << i;
  }
}

}  // namespace
}  // namespace imubench::synth

namespace imubench::synth {
namespace {

TEST(SynthDeterminism, GenerateIntoReusedBuffersGivesFreshBytes) {
  const char* cfgs[] = {
      "[source]\nscenario = \"calib_six_position\"\npreset = \"calib_thesis\"\n[synth.calib_six_position]\nsets = 2\n",
      "[source]\nscenario = \"daily_activity\"\npreset = \"wagyromag\"\nduration_s = 90.0\n",
      "[source]\nscenario = \"limb_pitch\"\npreset = \"thesis_white\"\nduration_s = 30.0\n",
      ("[source]\nscenario = \"daily_activity\"\npreset = \"mems16\"\n[synth.timing]\ndrop_prob = 0.02\njitter_s = 0.003\n"
       "jitter_mode = \"timestamp\"\n"),  // one literal in two pieces (parenthesised: not a missing comma)
      "[source]\nscenario = \"calib_sphere\"\npreset = \"ideal\"\n[synth.calib_sphere]\nsets = 1\nrandom_holes = 3\n"};
  SynthResult reused;
  for (int round = 0; round < 2; ++round)
    for (const char* c : cfgs) {
      const Scenario s = test::scenario_from(c);
      s.generate_into(55 + std::uint64_t(round), 3, reused);
      std::ostringstream a, b;
      write_synth_csv(a, reused);
      write_synth_csv(b, s.generate(55 + std::uint64_t(round), 3));
      ASSERT_EQ(a.str(), b.str()) << c;
    }
}

}  // namespace
}  // namespace imubench::synth
