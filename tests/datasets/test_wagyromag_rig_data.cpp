// Wagyromag rig loader on the real recordings: shapes, rate, calibration sanity (|a| ≈ g at rest),
// the reference angle range, the intensity reference statistics of
// docs/studies/detection.md#reference-statistics and the preprocessing numbers of
// docs/studies/orientation.md#preprocessing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/datasets/wagyromag_rig.hpp"
#include "support/test_support.hpp"

namespace ds = imubench::datasets;
using imubench::kRadToDeg;

TEST(WagyromagRigData, ShapesRatesAndRestGravityWithinSpec) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig/pitch_fast_slow_01.csv");
  const auto d = ds::make_dataset("wagyromag_rig");
  const auto ids = d->recordings();
  ASSERT_EQ(ids.size(), 12u);
  double intense_sum = 0;
  for (const auto& id : ids) {
    const auto r = d->load(id);
    const auto& s = r.series;
    EXPECT_GE(s.size(), 2000u) << id;
    EXPECT_LE(s.size(), 3600u) << id;
    EXPECT_EQ(s.fs_hz, 40.0);
    EXPECT_TRUE(s.units.all_si());
    EXPECT_TRUE(s.has_mag);
    ASSERT_TRUE(s.truth.has_value());
    EXPECT_DOUBLE_EQ(s.t_s[1] - s.t_s[0], 0.025);
    EXPECT_EQ(r.scalars.at("gravity_m_s2"), 9.797024);
    const auto& ang = r.channels.at("angle_ref_deg");
    ASSERT_EQ(ang.size(), s.size());
    // rest: the first 40 samples
    double an = 0, off = 0;
    for (std::size_t k = 0; k < 40; ++k) {
      const auto& a = s.acc_b[k];
      an += a.norm() / 9.797024;
      const double theta_a = std::atan2(std::hypot(a.y(), a.z()), -a.x()) * kRadToDeg;
      off += theta_a - ang[k];
    }
    an /= 40;
    off /= 40;
    EXPECT_GE(an, 0.985) << id;  // measured 0.99-1.03 (two decimals)
    EXPECT_LE(an, 1.035) << id;
    if (id == "pitch_fast_slow_12") {
      EXPECT_NEAR(off, 0.81, 0.05) << id;
    } else {
      EXPECT_GE(off, -1.58 - 0.05) << id;
      EXPECT_LE(off, -0.75 + 0.05) << id;
    }
    double lo = 1e9, hi = -1e9;
    for (double a : ang)
      if (std::isfinite(a)) lo = std::min(lo, a), hi = std::max(hi, a);
    EXPECT_GE(lo, 20.0) << id;
    EXPECT_LE(hi, 92.0) << id;
    // intensity reference and the rig gyro against the reference rate
    const auto& act = s.truth->intensity;
    const double frac = static_cast<double>(std::count(act.begin(), act.end(), 1)) / static_cast<double>(act.size());
    intense_sum += frac;
    EXPECT_GE(frac, 0.37 - 0.01) << id;
    EXPECT_LE(frac, 0.61 + 0.01) << id;
    const auto& rate = r.channels.at("rate_ref_deg_s");
    double sgr = 0, srr = 0, sgg = 0, sg = 0, sr = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (!std::isfinite(rate[k])) continue;
      const double g = s.gyr_b[k].y() * kRadToDeg;
      sgr += g * rate[k], srr += rate[k] * rate[k], sgg += g * g, sg += g, sr += rate[k];
      ++n;
    }
    const double nn = static_cast<double>(n);
    const double corr = (sgr - sg * sr / nn) / std::sqrt((srr - sr * sr / nn) * (sgg - sg * sg / nn));
    const double gain = sgr / srr;
    // docs/studies/orientation.md#preprocessing: from sample 300 on, the accelerometer angle alone
    // has RMSE 14.8-22.9 deg and the integral of the rig gyro (y) alone 9-323 deg.
    double se_acc = 0, se_gyr = 0, theta_g = ang[0];
    std::size_t ne = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (k > 0) theta_g += s.gyr_b[k].y() * kRadToDeg * s.dt(k);
      if (k < 300 || !std::isfinite(ang[k])) continue;
      const auto& a = s.acc_b[k];
      const double theta_a = std::atan2(std::hypot(a.y(), a.z()), -a.x()) * kRadToDeg;
      se_acc += (theta_a - ang[k]) * (theta_a - ang[k]);
      se_gyr += (theta_g - ang[k]) * (theta_g - ang[k]);
      ++ne;
    }
    const double rmse_acc = std::sqrt(se_acc / static_cast<double>(ne)), rmse_gyr = std::sqrt(se_gyr / static_cast<double>(ne));
    EXPECT_GE(rmse_acc, 14.8 - 0.05) << id;
    EXPECT_LE(rmse_acc, 22.9 + 0.05) << id;
    EXPECT_GE(rmse_gyr, 9.0 - 0.5) << id;
    EXPECT_LE(rmse_gyr, 323.0 + 0.5) << id;
    std::printf("%s: N=%zu |a|/g rest=%.4f offset=%.3f deg range=%.1f..%.1f deg intense=%.3f corr=%.4f gain=%.4f "
                "rmse acc-only=%.2f gyro-only=%.1f deg lost=%s\n",
                id.c_str(), s.size(), an, off, lo, hi, frac, corr, gain, rmse_acc, rmse_gyr, r.attributes.at("lost_packets").c_str());
    EXPECT_GE(std::abs(corr), 0.99) << id;
    EXPECT_GE(std::abs(gain), 0.995) << id;
    EXPECT_LE(std::abs(gain), 1.02) << id;
  }
  std::printf("mean intense fraction %.4f\n", intense_sum / static_cast<double>(ids.size()));
  EXPECT_NEAR(intense_sum / static_cast<double>(ids.size()), 0.48, 0.01 + 0.005);
}

TEST(WagyromagRigData, RawSeriesIsCountsAndCalibrationInvertsIt) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig/calibration.json");
  const auto raw = ds::make_dataset("wagyromag_rig_raw")->load("pitch_fast_slow_01");
  const auto cal = ds::make_dataset("wagyromag_rig")->load("pitch_fast_slow_01");
  EXPECT_EQ(raw.series.units.acc, imubench::TriadUnits::counts);
  EXPECT_EQ(raw.series.units.gyr, imubench::TriadUnits::counts);
  EXPECT_EQ(raw.series.units.mag, imubench::TriadUnits::counts);
  const auto c = ds::wagyromag_calibration();
  EXPECT_EQ(c.acc.unit_in, "counts");
  EXPECT_EQ(c.acc.unit_out, "m_s2");
  EXPECT_EQ(c.gyr.unit_out, "dps");
  EXPECT_EQ(c.mag.unit_out, "gauss");
  // y = A u + b round trip on sample 100 (acc, with the loader's X/Z swap undone)
  const auto& a = cal.series.acc_b[100];
  const imubench::Vec3 u(a.z(), a.y(), a.x());
  EXPECT_LT((c.acc.apply(u) - raw.series.acc_b[100]).norm(), 1e-9);
  // ~0.022 g per count (docs/studies/calibration.md#synthetic-device)
  EXPECT_NEAR(1.0 / c.acc.A(0, 0), 0.022 * 9.797024, 0.003 * 9.797024);
  EXPECT_THROW((void)ds::make_dataset("wagyromag_rig")->load("pitch_fast_slow_99"), std::invalid_argument);
}
