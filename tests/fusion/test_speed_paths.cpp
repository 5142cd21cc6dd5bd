// The shortcuts of the batch paths must not change a number: the kf's steady-state loop and the
// gated filters' preset marker.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "algorithms/fusion/angle_kalman.hpp"
#include "algorithms/fusion/ekf_common.hpp"
#include "algorithms/fusion/gated_marker.hpp"
#include "algorithms/fusion/madgwick.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"

using namespace imubench;
using namespace imubench::test;

TEST(AngleKalmanRun, BatchEqualsStepBitwiseAndFreezesWithin1e8DegOfTheFullRecursion) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::size_t N = 100000;  // 42 min at 40 Hz: longer than any record of the studies
  std::vector<double> w(N), z(N), dt(N, 0.025);
  for (std::size_t k = 1; k < N; ++k) dt[k] = static_cast<double>(k) / 40.0 - static_cast<double>(k - 1) / 40.0;  // as ImuSeries::dt
  for (std::size_t k = 0; k < N; ++k) w[k] = 10.0 * std::sin(0.01 * k) + n(rng), z[k] = 30.0 * std::cos(0.01 * k) + n(rng);
  for (std::size_t k = 2500; k < 2510; ++k) dt[k] = 0.025 + 1e-4 * static_cast<double>(k - 2499);  // jitter
  dt[40000] = 0.05;                                                                                   // a dropped sample
  double worst = 0.0;
  for (const bool joseph : {false, true})
    for (const double r : {1e-3, 0.05, 5.0, 500.0, 1e6}) {
      AngleKalman batch, streamed, full;
      full.allow_freeze = false;
      batch.init(z[0]), streamed.init(z[0]), full.init(z[0]);
      std::vector<double> out(N);
      const std::size_t frozen = batch.run(w.data(), z.data(), dt.data(), N, 0.3, 0.01, r, joseph, out.data());
      // Taken, and again after each dt change (measured 83-94 % of the samples).
      EXPECT_GT(frozen, 3 * N / 4) << "r=" << r << " joseph=" << joseph;
      double d = 0.0;
      for (std::size_t k = 0; k < N; ++k) {
        streamed.step(w[k], z[k], dt[k], 0.3, 0.01, r, joseph);
        full.step(w[k], z[k], dt[k], 0.3, 0.01, r, joseph);
        ASSERT_EQ(out[k], streamed.th) << "sample " << k << " r=" << r << " joseph=" << joseph;
        d = std::max(d, std::abs(out[k] - full.th));
      }
      EXPECT_FALSE(full.frozen);
      EXPECT_LT(d, 1e-8) << "r=" << r << " joseph=" << joseph;  // measured at most 3.2e-9 deg
      worst = std::max(worst, d);
    }
  std::printf("largest |frozen - full recursion| over the cases: %.3g deg\n", worst);
}

// What a filter shares across evaluations of one series (OrientationFilter::shared_inputs: the
// gating marker, QUEST attitudes, the 1-D inputs), computed once and handed over, gives the numbers
// of a run that computes everything itself, bitwise, for every registered filter and twice over
// (a preset value is consumed by one run).
TEST(SharedInputs, PresetInputsGiveTheSameOutputBitwiseForEveryFilter) {
  const SignalOptions o{.fs_hz = 40.0, .duration_s = 30.0, .gyr_noise_rad_s = 0.01, .acc_noise_m_s2 = 0.2, .mag_noise_ut = 0.5};
  const ImuSeries s = make_pitch_series(0.7, 0.4, 0.2, o);
  std::size_t sharing = 0;
  for (const AlgorithmInfo* a : algorithms_of(Family::filter)) {
    const bool has_mode = std::any_of(a->params.begin(), a->params.end(), [](const ParamSpec& p) { return p.name == "mode"; });
    for (const char* mode : {"9d", "6d"}) {
      if (!has_mode && std::string(mode) == "6d") continue;
      const ParamSet ps = has_mode ? ParamSet{{"mode", std::string(mode)}} : ParamSet{};
      SCOPED_TRACE(a->name + " " + mode);
      const FilterOutput ref = make_filter(a->name, ps)->run(s, true);
      auto f = make_filter(a->name, ps);
      std::vector<SharedInput> inputs = f->shared_inputs();
      if (inputs.empty()) continue;
      ++sharing;
      std::vector<std::shared_ptr<const void>> values;
      for (auto& in : inputs) values.push_back(in.compute(s));
      for (int rep = 0; rep < 2; ++rep) {
        for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i].use(values[i]);
        const FilterOutput out = f->run(s, true);
        ASSERT_EQ(out.angle_rad, ref.angle_rad);
        for (std::size_t k = 0; k < s.size(); ++k) ASSERT_EQ(out.q_eb[k].coeffs(), ref.q_eb[k].coeffs()) << k;
      }
    }
  }
  EXPECT_GE(sharing, 20u);  // every 1-D filter, the gated and the QUEST-measured EKFs
}

// A marker's key names its detector settings: different settings, different keys (a cache by key
// never hands one filter another's marker).
TEST(SharedInputs, MarkerKeysNameTheDetectorSettings) {
  std::size_t gated = 0;
  for (const AlgorithmInfo* a : algorithms_of(Family::filter)) {
    if (std::none_of(a->params.begin(), a->params.end(), [](const ParamSpec& p) { return p.name == "detector_threshold"; })) continue;
    ++gated;
    auto keys = [&](const ParamSet& ps) {
      std::vector<std::string> k;
      for (const auto& in : make_filter(a->name, ps)->shared_inputs()) k.push_back(in.key);
      return k;
    };
    EXPECT_NE(keys({}), keys({{"detector_threshold", 3.0}})) << a->name;
  }
  EXPECT_GE(gated, 4u);
}

// madgwick's double step is arranged for latency; the reference here is the textbook step on the
// exposed gradient (the original expression order): q̇ = ½ q ⊗ ω − β ∇/|∇|, q ← normalise(q + q̇ dt).
TEST(Madgwick, LatencyArrangedStepEqualsTextbookStepTo1e12) {
  const SignalOptions o{.fs_hz = 100.0, .duration_s = 120.0, .gyr_noise_rad_s = 0.02, .acc_noise_m_s2 = 0.3, .mag_noise_ut = 1.0};
  const ImuSeries s = make_pitch_series(0.9, 0.5, 0.3, o);
  const Quat q0 = Quat(Eigen::AngleAxisd(0.4, Vec3(0.3, -0.5, 0.8).normalized()));
  for (const char* mag_ref : {"correct", "xio2011"})
    for (const bool marg : {true, false}) {
      auto f = make_filter("madgwick", {{"beta", 0.3}, {"mag_ref", std::string(mag_ref)}});
      f->reset(s.fs_hz, &q0);
      Eigen::Vector4d q;
      const Quat qn = enu_to_nwu(q0);
      q << qn.w(), qn.x(), qn.y(), qn.z();
      const double bs = std::string(mag_ref) == "xio2011" ? 0.5 : 1.0;
      double worst = 0.0;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const Vec3* m = marg ? &s.mag_b[k] : nullptr;
        f->update(s.gyr_b[k], s.acc_b[k], m, s.dt(k));
        const Vec3& w = s.gyr_b[k];
        Eigen::Vector4d qd(0.5 * (-q[1] * w.x() - q[2] * w.y() - q[3] * w.z()), 0.5 * (q[0] * w.x() + q[2] * w.z() - q[3] * w.y()),
                           0.5 * (q[0] * w.y() - q[1] * w.z() + q[3] * w.x()), 0.5 * (q[0] * w.z() + q[1] * w.y() - q[2] * w.x()));
        const Eigen::Vector4d g = Madgwick::gradient(q, s.acc_b[k], m, bs);
        qd -= 0.3 * g.normalized();
        q = (q + qd * s.dt(k)).normalized();
        const Quat ref = nwu_to_enu(Quat(q[0], q[1], q[2], q[3]));
        worst = std::max(worst, (f->q_eb().coeffs() - ref.coeffs()).cwiseAbs().maxCoeff());
      }
      EXPECT_LT(worst, 1e-12) << mag_ref << " marg=" << marg;
      std::printf("madgwick %s marg=%d: largest quaternion component difference %.3g\n", mag_ref, marg, worst);
    }
}

// madgwick's run() loops over the step without a virtual call per sample; every output must be the
// one update() / q_eb() / angle() give (both modes, both field references, both precisions, a record
// with a zero accelerometer sample and one without a magnetometer).
TEST(Madgwick, BatchPathEqualsStreamingBitwise) {
  const SignalOptions o{.fs_hz = 100.0, .duration_s = 60.0, .gyr_noise_rad_s = 0.02, .acc_noise_m_s2 = 0.3, .mag_noise_ut = 1.0};
  ImuSeries s = make_pitch_series(0.9, 0.5, 0.3, o);
  s.acc_b[1000] = Vec3::Zero();
  s.mag_b[2000] = Vec3::Zero();
  ImuSeries no_mag = s;
  no_mag.has_mag = false;
  no_mag.mag_b.clear();
  for (const ImuSeries* series : {&s, &no_mag})
    for (const char* mode : {"9d", "6d"})
      for (const char* mag_ref : {"correct", "xio2011"})
        for (const char* precision : {"double", "float32"}) {
          const ParamSet ps{{"mode", std::string(mode)}, {"mag_ref", std::string(mag_ref)}, {"precision", std::string(precision)}};
          auto f = make_filter("madgwick", ps);
          const FilterOutput ref = f->run_streaming(*series, true, true);
          const FilterOutput out = f->run(*series, true, true);
          ASSERT_EQ(out.q_eb.size(), series->size());
          ASSERT_EQ(out.angle_rad, ref.angle_rad) << mode << " " << mag_ref << " " << precision;
          for (std::size_t k = 0; k < series->size(); ++k)
            ASSERT_EQ(out.q_eb[k].coeffs(), ref.q_eb[k].coeffs()) << mode << " " << mag_ref << " " << precision << " " << k;
          const FilterOutput q_only = f->run(*series, true, false), angle_only = f->run(*series, false, true);
          EXPECT_TRUE(q_only.angle_rad.empty());
          EXPECT_TRUE(angle_only.q_eb.empty());
          ASSERT_EQ(angle_only.angle_rad, ref.angle_rad);
          for (std::size_t k = 0; k < series->size(); ++k) ASSERT_EQ(q_only.q_eb[k].coeffs(), ref.q_eb[k].coeffs());
          // The double output is r n, unit to round-off (float32: the C code's own normalisation).
          EXPECT_NEAR(out.q_eb.back().norm(), 1.0, std::string(precision) == "double" ? 1e-15 : 1e-6);
        }
}
