// Dataset adapters on small fixtures (tests/data/rig, .mat files written here): the conversions
// computed by hand, and malformed inputs failing with the file (and line) named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/broad.hpp"
#include "experiments/datasets/calibration_sessions.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/datasets/mat_file.hpp"
#include "experiments/datasets/pyshoe_vicon.hpp"
#include "experiments/datasets/reference_rules.hpp"
#include "experiments/datasets/wagyromag_rig.hpp"

namespace ds = imubench::datasets;
namespace fs = std::filesystem;
using imubench::Vec3;

namespace {
fs::path rig(const std::string& n) { return fs::path(IMUBENCH_SOURCE_DIR) / "tests/data/rig" / n; }
fs::path tmp(const std::string& n) { return fs::path(::testing::TempDir()) / n; }

template <typename F>
void expect_error(F&& f, const std::string& a, const std::string& b) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << a << " ... " << b;
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(a), std::string::npos) << m;
    EXPECT_NE(m.find(b), std::string::npos) << m;
  }
}

ds::RigFiles rig_files(const std::string& csv = "pitch_fast_slow_01.csv", const std::string& cal = "calibration.json",
                       const std::string& lut = "angle_lut.csv") {
  return {rig(csv), rig(cal), rig(lut)};
}

ds::MatWriteVar real(const std::string& name, std::size_t r, std::size_t c, std::vector<double> v) {
  return {name, ds::MatWriteVar::Kind::real, r, c, std::move(v), {}};
}
}  // namespace

TEST(WagyromagRigFixture, CalibrationSwapsAndSignsMatchHandComputation) {
  const auto r = ds::load_wagyromag_file(rig_files(), "pitch_fast_slow_01", false);
  const auto& s = r.series;
  ASSERT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s.t_s[3], 3.0 / 40.0);
  // acc (800,800,840): u = (y - ba)/4 = (0,0,10) m/s², X and Z swapped -> (10,0,0)
  EXPECT_LT((s.acc_b[0] - Vec3(10, 0, 0)).norm(), 1e-12);
  // gyro: Gx 775 on row 1 -> +100 deg/s; Gz 393 on row 2 -> +50 deg/s, z negated
  EXPECT_NEAR(s.gyr_b[1].x(), imubench::deg2rad(100.0), 1e-12);
  EXPECT_NEAR(s.gyr_b[2].z(), -imubench::deg2rad(50.0), 1e-12);
  EXPECT_LT(s.gyr_b[0].norm(), 1e-12);  // first sample subtracted
  // mag: (400-100, -100+100, 300-0)/1000 Gauss = (0.3, 0, 0.3) G -> uT, y and z negated
  EXPECT_LT((s.mag_b[0] - Vec3(30, 0, -30)).norm(), 1e-12);
  // reference: LUT raw*0.5+10, raw 0 invalid
  const auto& a = r.channels.at("angle_ref_deg");
  EXPECT_DOUBLE_EQ(a[0], 33.5);
  EXPECT_DOUBLE_EQ(a[1], 34.0);
  EXPECT_TRUE(std::isnan(a[2]));
  EXPECT_NEAR(s.truth->angle_rad[3], imubench::deg2rad(35.0), 1e-15);
  EXPECT_EQ(r.attributes.at("lost_packets"), "1");  // 99 -> 1 skips packet 0
  EXPECT_EQ(r.attributes.at("invalid_reference_samples"), "1");
  EXPECT_EQ(r.scalars.at("gravity_m_s2"), 9.797024);
  EXPECT_EQ(s.truth->earth.gravity_m_s2, 9.797024);
}

TEST(WagyromagRigFixture, DroppingTheFirstRowAsTheInmed2014ReaderShiftsEverythingByOne) {
  const auto all = ds::load_wagyromag_file(rig_files(), "pitch_fast_slow_01", false);
  const auto r = ds::load_wagyromag_file(rig_files(), "pitch_fast_slow_01", false, ds::RigFirstRow::drop);
  const auto& s = r.series;
  ASSERT_EQ(s.size(), all.series.size() - 1);
  EXPECT_EQ(r.attributes.at("first_data_row"), "dropped (INMED 2014 reader)");
  EXPECT_EQ(all.attributes.at("first_data_row"), "kept");
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(s.acc_b[k], all.series.acc_b[k + 1]);
    EXPECT_EQ(s.mag_b[k], all.series.mag_b[k + 1]);
    // the gyro rest offset comes from the new first row (the file's second)
    EXPECT_LT((s.gyr_b[k] - (all.series.gyr_b[k + 1] - all.series.gyr_b[1])).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(s.t_s[k], static_cast<double>(k) / 40.0);
  }
  EXPECT_LT(s.gyr_b[0].norm(), 1e-12);
  EXPECT_EQ(r.channels.at("angle_raw")[0], all.channels.at("angle_raw")[1]);
}

TEST(WagyromagRigFixture, RawModeKeepsCountsAndModelsRoundTrip) {
  const auto r = ds::load_wagyromag_file(rig_files(), "pitch_fast_slow_01", true);
  EXPECT_EQ(r.series.units.acc, imubench::TriadUnits::counts);
  EXPECT_EQ(r.series.acc_b[0], Vec3(800, 800, 840));
  const auto c = ds::wagyromag_calibration(rig("calibration.json"));
  EXPECT_LT((c.acc.apply(Vec3(0, 0, 10)) - Vec3(800, 800, 840)).norm(), 1e-12);
  EXPECT_LT((c.gyr.apply(Vec3(100, 0, 50)) - Vec3(775, 765, 393)).norm(), 1e-12);
  EXPECT_LT((c.mag.apply(Vec3(0.3, 0, 0.3)) - Vec3(400, -100, 300)).norm(), 1e-12);
}

TEST(WagyromagRigFixture, MalformedFilesNameFileAndLine) {
  expect_error([] { (void)ds::load_wagyromag_file(rig_files("bad_first_line.csv"), "x", false); }, rig("bad_first_line.csv").string() + ":1:",
               "WAGYRO");
  expect_error([] { (void)ds::load_wagyromag_file(rig_files("bad_number.csv"), "x", false); }, rig("bad_number.csv").string() + ":4:",
               "column \"Ay\": non-numeric field \"8x0\"");
  expect_error([] { (void)ds::load_wagyromag_file(rig_files("missing.csv"), "x", false); }, rig("missing.csv").string(), "file not found");
  expect_error([] { (void)ds::load_wagyromag_file(rig_files("pitch_fast_slow_01.csv", "calibration_missing_kg.json"), "x", false); },
               rig("calibration_missing_kg.json").string(), "missing entry \"Kg\"");
  expect_error([] { (void)ds::load_wagyromag_file(rig_files("pitch_fast_slow_01.csv", "calibration_invalid.json"), "x", false); },
               rig("calibration_invalid.json").string(), "invalid JSON");
  expect_error([] { (void)ds::load_wagyromag_file(rig_files("pitch_fast_slow_01.csv", "calibration.json", "lut_not_increasing.csv"), "x", false); },
               rig("lut_not_increasing.csv").string() + ":4:", "raw values must increase");
}

TEST(BroadFixture, TruthGroupsAndShapeErrors) {
  const auto p = tmp("imubench_broad_fixture.mat");
  const double nan = std::nan("");
  ds::write_mat(p,
                {real("imu_gyr", 3, 3, {0, 0, 0, 0.1, 0, 0, 0, 0, 0}), real("imu_acc", 3, 3, {0, 0, 9.8, 0, 0, 9.8, 0, 0, 9.8}),
                 real("imu_mag", 3, 3, {20, 0, -40, 20, 0, -40, 20, 0, -40}), real("opt_quat", 3, 4, {1, 0, 0, 0, nan, nan, nan, nan, 0, 0, 0, 1}),
                 real("sampling_rate", 1, 1, {285.714}), {"movement", ds::MatWriteVar::Kind::logical, 3, 1, {0, 1, 0}, {}}},
                ds::MatVersion::v5_compressed);
  const auto r = ds::load_broad_file(p, {}, "fixture");
  ASSERT_EQ(r.series.size(), 3u);
  EXPECT_NEAR(r.series.t_s[2], 2.0 / 285.714, 1e-15);
  EXPECT_TRUE(std::isnan(r.series.truth->q_eb[1].w()));
  EXPECT_EQ(r.series.truth->q_eb[2].z(), 1.0);
  EXPECT_EQ(r.series.truth->active, (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(r.scalars.at("quat_nan_samples"), 1.0);

  const auto bad = tmp("imubench_broad_bad.mat");
  ds::write_mat(bad, {real("imu_gyr", 3, 2, {0, 0, 0, 0, 0, 0})}, ds::MatVersion::v5);
  expect_error([&] { (void)ds::load_broad_file(bad, {}, "bad"); }, bad.string() + ": variable \"imu_gyr\"", "shape 3x2, expected Nx3");
  ds::write_mat(bad, {real("imu_gyr", 3, 3, std::vector<double>(9, 0.0))}, ds::MatVersion::v5);
  expect_error([&] { (void)ds::load_broad_file(bad, {}, "bad"); }, bad.string() + ": variable \"imu_acc\" not found", "imu_gyr");
  fs::remove(p);
  fs::remove(bad);
}

TEST(PyshoeFixture, ImuColumnsLabelsAndViconRule) {
  const auto p = tmp("imubench_pyshoe_fixture.mat");
  const std::size_t n = 20;
  std::vector<double> imu, ts, gt, zv;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.005 * static_cast<double>(k);
    imu.insert(imu.end(), {0, 0, 9.8, 0.1, 0.2, 0.3});
    ts.push_back(t);
    // still for 10 samples, then 0.5 m/s along x
    gt.insert(gt.end(), {k < 10 ? 0.0 : 0.5 * (t - 0.045), 0, 0});
    zv.push_back(k < 10 ? 1 : 0);
  }
  ds::write_mat(p, {real("imu", n, 6, imu), real("ts", 1, n, ts), real("gt", n, 3, gt), real("zv_shoe_opt", 1, n, zv), real("G_shoe_opt", 1, 1, {2.5e6}),
                    {"best_detector", ds::MatWriteVar::Kind::text, 0, 0, {}, "shoe"}},
                ds::MatVersion::v5);
  const auto r = ds::load_pyshoe_file(p, "fixture");
  EXPECT_EQ(r.series.acc_b[0], Vec3(0, 0, 9.8));
  EXPECT_EQ(r.series.gyr_b[0], Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(r.channels.at("zv_shoe_opt"), zv);
  EXPECT_EQ(r.scalars.at("G_shoe_opt"), 2.5e6);
  EXPECT_EQ(r.attributes.at("best_detector"), "shoe");
  const auto& act = r.series.truth->active;
  EXPECT_EQ(act[0], 0);
  EXPECT_EQ(act[14], 1);  // m(k) averages gt[k-3..k+1]: all moving from k = 13; flat copies after L-4
  EXPECT_NEAR(r.channels.at("vicon_speed_m_s")[14], 0.5, 1e-9);
  EXPECT_EQ(r.channels.at("vicon_speed_m_s")[n - 1], 0.0);
  fs::remove(p);
}

TEST(ReferenceRules, RateRmsAndViconSpeedOnKnownSignals) {
  // angle = 2 deg per sample at 40 Hz -> 80 deg/s everywhere, RMS 80
  std::vector<double> ang(100);
  for (std::size_t k = 0; k < ang.size(); ++k) ang[k] = 2.0 * static_cast<double>(k);
  const auto r = ds::rig_rate_rms_deg_s(ang);
  for (double x : r) EXPECT_NEAR(x, 80.0, 1e-12);
  EXPECT_EQ(ds::above(r, 35.0)[50], 1);
  // NaN samples are skipped in the RMS, and propagate in the derivative
  ang[50] = std::nan("");
  const auto rate = ds::central_difference_rate(ang, 40.0);
  EXPECT_TRUE(std::isnan(rate[49]) && std::isnan(rate[51]));
  EXPECT_NEAR(ds::centred_rms(rate, 41)[50], 80.0, 1e-12);
  EXPECT_THROW((void)ds::centred_rms(rate, 40), std::invalid_argument);
  // uniform motion: the 5-sample mean moves at the true speed
  std::vector<Vec3> gt(30);
  std::vector<double> ts(30);
  for (std::size_t k = 0; k < 30; ++k) ts[k] = 0.005 * static_cast<double>(k), gt[k] = Vec3(0.3, 0.4, 0) * ts[k];
  const auto v = ds::vicon_speed(gt, ts);
  for (std::size_t k = 3; k + 5 < 30; ++k) EXPECT_NEAR(v[k], 0.5, 1e-9) << k;
  EXPECT_NEAR(v[0], 0.0, 1e-12);  // edges copy m(3)
  EXPECT_EQ(v[29], v[28]);
}

TEST(DatasetRegistry, NamesAndUnknownName) {
  const auto names = ds::dataset_names();
  for (const char* n : {"wagyromag_rig", "wagyromag_rig_inmed2014", "wagyromag_rig_raw", "broad", "pyshoe_vicon", "imucal_ferraris",
                        "imu_tk_xsens", "sunsided_sphere", "ck_tumble"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  expect_error([] { (void)ds::make_dataset("nope"); }, "unknown dataset \"nope\"", "broad");
}

TEST(SectionsFromLabels, RunsBecomePosesAndTurns) {
  imubench::ImuSeries s;
  s.label = {"", "x_p", "x_p", "", "z_rot", "z_rot", "pose_03"};
  ds::sections_from_labels(s);
  ASSERT_EQ(s.truth->poses.size(), 2u);
  EXPECT_EQ(s.truth->poses[0].start, 1u);
  EXPECT_EQ(s.truth->poses[0].end, 3u);
  EXPECT_EQ(s.truth->poses[1].label, "pose_03");
  ASSERT_EQ(s.truth->turns.size(), 1u);
  EXPECT_EQ(s.truth->turns[0].axis_b, Vec3::UnitZ());
  EXPECT_EQ(s.truth->turns[0].start, 4u);
  EXPECT_EQ(s.truth->turns[0].end, 6u);
}

TEST(DatasetRegistry, MissingDataRootSaysWhatIsMissing) {
  const char* old = std::getenv("IMUBENCH_DATA");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("IMUBENCH_DATA", "/nonexistent/imubench-data", 1);
  expect_error([] { (void)ds::make_dataset("broad")->recordings(); }, "/nonexistent/imubench-data", "IMUBENCH_DATA");
  expect_error([] { (void)ds::make_dataset("wagyromag_rig")->load("pitch_fast_slow_01"); }, "/nonexistent/imubench-data", "does not exist");
  if (old != nullptr) ::setenv("IMUBENCH_DATA", saved.c_str(), 1);
  else ::unsetenv("IMUBENCH_DATA");
}
