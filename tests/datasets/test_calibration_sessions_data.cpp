// Calibration-session loaders on the real files: the file facts of
// docs/studies/calibration.md#facts-of-the-recordings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/dataset.hpp"
#include "support/test_support.hpp"

namespace ds = imubench::datasets;
using imubench::TriadUnits;
using imubench::Vec3;

TEST(CalibrationSessionsData, ImucalAnnotatedCountsAndPositiveRotations) {
  IMUBENCH_REQUIRE_DATA("calibration/imucal-ferraris/annotated_session.csv");
  const auto r = ds::make_dataset("imucal_ferraris")->load("annotated_session");
  const auto& s = r.series;
  EXPECT_EQ(s.size(), 9414u);
  EXPECT_EQ(s.units.acc, TriadUnits::counts);
  EXPECT_EQ(s.units.gyr, TriadUnits::counts);
  EXPECT_DOUBLE_EQ(s.fs_hz, 204.8);
  for (std::size_t k = 1; k < s.size(); ++k) ASSERT_NEAR(s.t_s[k] - s.t_s[k - 1], 1.0 / 204.8, 1e-12) << k;  // contiguous once sorted
  ASSERT_TRUE(s.truth.has_value());
  EXPECT_EQ(s.truth->poses.size(), 6u);
  ASSERT_EQ(s.truth->turns.size(), 3u);
  // Half the difference of the axis-up and axis-down means is the scale (counts per g): compare
  // with the reference Ferraris result shipped with imucal, K_a (counts per m/s²) × 9.81.
  std::ifstream in(imubench::test::data_root() / "calibration/imucal-ferraris/reference/example_cal.json");
  const auto ref = nlohmann::json::parse(in);
  Vec3 up = Vec3::Zero(), down = Vec3::Zero();
  for (const auto& p : s.truth->poses) {
    Vec3 m = Vec3::Zero();
    for (std::size_t k = p.start; k < p.end; ++k) m += s.acc_b[k];
    m /= static_cast<double>(p.end - p.start);
    const int ax = p.label[0] - 'x';
    (p.label[2] == 'p' ? up : down)[ax] = m[ax];
  }
  for (int ax = 0; ax < 3; ++ax) {
    const double k_counts_per_g = (up[ax] - down[ax]) / 2.0;
    const double k_ref = ref["K_a"][ax][ax].get<double>() * 9.81;
    std::printf("annotated axis %d: %.1f counts per g (reference %.1f)\n", ax, k_counts_per_g, k_ref);
    EXPECT_NEAR(k_counts_per_g, k_ref, 0.01 * k_ref) << ax;
  }
  const double expect[3] = {944, 1087, 840};
  for (const auto& t : s.truth->turns) {
    const int ax = t.label[0] - 'x';
    double m = 0;
    for (std::size_t k = t.start; k < t.end; ++k) m += s.gyr_b[k][ax];
    m /= static_cast<double>(t.end - t.start);
    std::printf("annotated %s: mean gyr %.1f counts\n", t.label.c_str(), m);
    EXPECT_NEAR(m, expect[ax], 2.0) << t.label;
  }
}

TEST(CalibrationSessionsData, ImucalExampleSectionsAndTurnAngles) {
  IMUBENCH_REQUIRE_DATA("calibration/imucal-ferraris/example_ferraris_session_list.json");
  const auto r = ds::make_dataset("imucal_ferraris")->load("example_ferraris_session");
  const auto& s = r.series;
  EXPECT_EQ(s.size(), 10376u);
  EXPECT_TRUE(s.units.all_si());
  ASSERT_EQ(s.label.size(), s.size());
  EXPECT_EQ(s.label[540], "x_p");
  EXPECT_EQ(s.label[539], "");
  EXPECT_EQ(s.label[1270], "x_p");
  EXPECT_EQ(s.label[1271], "");
  ASSERT_EQ(s.truth->turns.size(), 3u);
  // The integrals of docs/studies/calibration.md#facts-of-the-recordings are after removing the
  // expected Ferraris gyro bias b_g.
  const double expect[3] = {-370.1, -353.7, -359.4};
  const double bias_dps[3] = {-0.600, -0.370, 0.059};
  for (const auto& t : s.truth->turns) {
    const int ax = t.label[0] - 'x';
    double angle = 0;
    for (std::size_t k = t.start; k < t.end; ++k) angle += s.gyr_b[k][ax] / s.fs_hz;
    const double raw_deg = imubench::rad2deg(angle);
    const double corrected = raw_deg - bias_dps[ax] * static_cast<double>(t.end - t.start) / s.fs_hz;
    std::printf("example %s: integral %.2f deg raw, %.2f deg after b_g\n", t.label.c_str(), raw_deg, corrected);
    EXPECT_NEAR(corrected, expect[ax], 0.1) << t.label;
  }
  for (const auto& p : s.truth->poses) {
    double n = 0;
    for (std::size_t k = p.start; k < p.end; ++k) n += s.acc_b[k].norm();
    EXPECT_NEAR(n / static_cast<double>(p.end - p.start), 9.81, 0.8) << p.label;  // |b_a| ~ 0.5 m/s², K_a up to 2 %
  }
}

TEST(CalibrationSessionsData, XsensCountsTimesAndInitialRest) {
  IMUBENCH_REQUIRE_DATA("calibration/imu_tk-xsens/xsens_acc.txt");
  const auto r = ds::make_dataset("imu_tk_xsens")->load("xsens");
  const auto& s = r.series;
  ASSERT_EQ(s.size(), 51175u);
  EXPECT_EQ(s.units.acc, TriadUnits::counts);
  EXPECT_NEAR(s.t_s.front(), 0.03, 0.005);
  EXPECT_NEAR(s.t_s.back(), 511.72, 0.005);
  Vec3 m = Vec3::Zero(), q = Vec3::Zero(), gm = Vec3::Zero(), gq = Vec3::Zero();
  for (std::size_t k = 0; k < 5000; ++k) m += s.acc_b[k], gm += s.gyr_b[k];
  m /= 5000, gm /= 5000;
  for (std::size_t k = 0; k < 5000; ++k) q += (s.acc_b[k] - m).cwiseAbs2(), gq += (s.gyr_b[k] - gm).cwiseAbs2();
  const double acc_sd = std::sqrt(q.sum() / 3 / 4999), gyr_sd = std::sqrt(gq.sum() / 3 / 4999);
  double lo = 1e9, hi = -1e9;
  for (const auto& g : s.gyr_b) lo = std::min(lo, g.minCoeff()), hi = std::max(hi, g.maxCoeff());
  std::printf("xsens rest sd acc %.2f gyr %.2f counts; gyro span %.0f..%.0f\n", acc_sd, gyr_sd, lo, hi);
  EXPECT_NEAR(acc_sd, 3.3, 1.0);
  EXPECT_NEAR(gyr_sd, 27.0, 8.0);
  EXPECT_EQ(lo, 856.0);
  EXPECT_EQ(hi, 65352.0);
}

TEST(CalibrationSessionsData, SunsidedSphereTwoRatesAndUnits) {
  IMUBENCH_REQUIRE_DATA("calibration/sunsided-sphere/hmc5883l_compass.mat");
  const auto d = ds::make_dataset("sunsided_sphere");
  const auto mag = d->load("hmc5883l");
  const auto mpu = d->load("mpu6050");
  EXPECT_EQ(mag.series.size(), 8190u);
  EXPECT_EQ(mpu.series.size(), 10528u);
  EXPECT_NEAR(mag.series.fs_hz, 77.04, 0.05);
  EXPECT_NEAR(mpu.series.fs_hz, 99.05, 0.05);
  EXPECT_TRUE(mag.series.has_mag);
  double lo = 1e9, hi = 0;
  for (const auto& h : mag.series.mag_b) lo = std::min(lo, h.norm()), hi = std::max(hi, h.norm());
  std::printf("sphere |mag| %.3f..%.3f G\n", lo / 100, hi / 100);
  EXPECT_NEAR(lo / 100, 0.42, 0.02);
  EXPECT_NEAR(hi / 100, 0.69, 0.02);
  double gmax = 0;
  for (const auto& g : mpu.series.gyr_b) gmax = std::max(gmax, g.cwiseAbs().maxCoeff());
  EXPECT_NEAR(imubench::rad2deg(gmax), 250.1, 0.2);
  const auto [tmin, tmax] = std::minmax_element(mpu.series.temp_c.begin(), mpu.series.temp_c.end());
  EXPECT_NEAR(*tmin, 24.67, 0.01);
  EXPECT_NEAR(*tmax, 25.05, 0.01);
}

TEST(CalibrationSessionsData, CkTumbleAccNormRange) {
  IMUBENCH_REQUIRE_DATA("calibration/ck-tumble/acc_mag_log.csv");
  const auto r = ds::make_dataset("ck_tumble")->load("acc_mag_log");
  ASSERT_EQ(r.series.size(), 12000u);
  EXPECT_TRUE(r.series.has_mag);
  double lo = 1e9, hi = 0;
  for (const auto& a : r.series.acc_b) lo = std::min(lo, a.norm()), hi = std::max(hi, a.norm());
  std::printf("ck_tumble |acc| %.3f..%.3f g\n", lo / imubench::kStandardGravity, hi / imubench::kStandardGravity);
  EXPECT_NEAR(lo / imubench::kStandardGravity, 0.55, 0.01);
  EXPECT_NEAR(hi / imubench::kStandardGravity, 1.38, 0.01);
}

TEST(DatasetRegistryData, EveryNameLoadsItsFirstRecording) {
  IMUBENCH_REQUIRE_DATA("broad/trials.json");
  for (const auto& name : ds::dataset_names()) {
    const auto d = ds::make_dataset(name);
    EXPECT_EQ(d->name(), name);
    const auto ids = d->recordings();
    ASSERT_FALSE(ids.empty()) << name;
    const auto r = d->load(ids.front());
    EXPECT_GT(r.series.size(), 0u) << name;
    EXPECT_EQ(r.id, ids.front());
  }
}
