// The `apply` input: generic CSV and .mat with unit flags, warnings for ignored columns, errors
// that name FILE:LINE (CSV) or file and variable (.mat).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/generic_recording.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace ds = imubench::datasets;
namespace fs = std::filesystem;
using imubench::TriadUnits;

namespace {
std::string fixture(const std::string& name) { return std::string(IMUBENCH_SOURCE_DIR) + "/tests/data/" + name; }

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
}  // namespace

TEST(GenericCsv, ReadsAllColumnsInSiAndWarnsOnceAboutExtra) {
  const auto r = ds::read_recording(fixture("generic_good.csv"));
  const auto& s = r.series;
  ASSERT_EQ(s.size(), 4u);
  EXPECT_TRUE(s.has_mag);
  EXPECT_TRUE(r.has_gyr && r.has_acc);
  EXPECT_NEAR(s.fs_hz, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.gyr_b[1].z(), 0.3);
  EXPECT_DOUBLE_EQ(s.mag_b[0].z(), -40.0);
  EXPECT_DOUBLE_EQ(s.temp_c[2], 25.2);
  EXPECT_EQ(s.label[2], "x_rot");
  EXPECT_TRUE(s.units.all_si());
  int extra = 0;
  for (const auto& w : r.warnings)
    if (w.find("ignored columns: extra") != std::string::npos) ++extra;
  EXPECT_EQ(extra, 1);
  EXPECT_EQ(r.warnings[0].rfind(fixture("generic_good.csv") + ":1:", 0), 0u) << r.warnings[0];
}

TEST(GenericCsv, UnitFlagsConvertToSiOrMarkCounts) {
  ds::RecordingOptions o;
  o.check_units = false;  // the fixture is SI: read as g and gauss it is implausible (test_input_checks.cpp)
  o.gyr_unit = ds::GyrUnit::dps;
  o.acc_unit = ds::AccUnit::g;
  o.mag_unit = ds::MagUnit::gauss;
  const auto r = ds::read_generic_csv(fixture("generic_good.csv"), o);
  EXPECT_NEAR(r.series.gyr_b[0].x(), 0.1 * imubench::kDegToRad, 1e-15);
  EXPECT_NEAR(r.series.acc_b[0].z(), 9.81 * imubench::kStandardGravity, 1e-12);
  EXPECT_NEAR(r.series.mag_b[0].x(), 2000.0, 1e-12);
  o.mag_unit = ds::MagUnit::nt;
  EXPECT_NEAR(ds::read_generic_csv(fixture("generic_good.csv"), o).series.mag_b[0].x(), 0.02, 1e-15);
  ds::RecordingOptions c;
  c.gyr_unit = ds::GyrUnit::counts;
  c.acc_unit = ds::AccUnit::counts;
  const auto rc = ds::read_generic_csv(fixture("generic_good.csv"), c);
  EXPECT_EQ(rc.series.units.gyr, TriadUnits::counts);
  EXPECT_EQ(rc.series.units.acc, TriadUnits::counts);
  EXPECT_EQ(rc.series.units.mag, TriadUnits::si);
  EXPECT_DOUBLE_EQ(rc.series.gyr_b[0].y(), 0.2);
}

TEST(GenericCsv, SixDFileHasNoMag) {
  const auto r = ds::read_generic_csv(fixture("generic_6d.csv"));
  EXPECT_FALSE(r.series.has_mag);
  EXPECT_TRUE(r.series.mag_b.empty());
  EXPECT_NEAR(r.series.fs_hz, 40.0, 1e-9);
  ds::RecordingOptions o;
  o.need_mag = true;
  expect_error([&] { (void)ds::read_generic_csv(fixture("generic_6d.csv"), o); }, fixture("generic_6d.csv") + ":1:",
               "missing column \"mag_x\"");
}

TEST(GenericCsv, ErrorsNameFileAndLine) {
  expect_error([] { (void)ds::read_generic_csv(fixture("broken_missing_column.csv")); },
               fixture("broken_missing_column.csv") + ":1:", "missing column \"gyr_z\"");
  expect_error([] { (void)ds::read_generic_csv(fixture("broken_non_numeric.csv")); },
               fixture("broken_non_numeric.csv") + ":4:", "non-numeric field \"abc\"");
  expect_error([] { (void)ds::read_generic_csv(fixture("broken_field_count.csv")); },
               fixture("broken_field_count.csv") + ":3:", "expected 7 fields");
  expect_error([] { (void)ds::read_generic_csv(fixture("empty.csv")); }, fixture("empty.csv") + ":1:", "empty file");
  expect_error([] { (void)ds::read_generic_csv(fixture("header_only.csv")); }, fixture("header_only.csv") + ":1:", "no data rows");
  expect_error([] { (void)ds::read_generic_csv(fixture("broken_time.csv")); }, fixture("broken_time.csv") + ":4:", "does not increase");
}

TEST(GenericCsv, UnitNamesParseAndRejectUnknown) {
  EXPECT_EQ(ds::parse_gyr_unit("dps"), ds::GyrUnit::dps);
  EXPECT_EQ(ds::parse_acc_unit("g"), ds::AccUnit::g);
  EXPECT_EQ(ds::parse_mag_unit("nt"), ds::MagUnit::nt);
  expect_error([] { (void)ds::parse_gyr_unit("deg"); }, "\"deg\"", "rad_s, dps, counts");
  expect_error([] { (void)ds::parse_mag_unit("T"); }, "\"T\"", "ut, gauss, nt, counts");
}

TEST(GenericMat, NamedVariablesColumnSelectionAndFs) {
  const fs::path p = fs::path(::testing::TempDir()) / "imubench_generic.mat";
  // pyshoe-like: imu N×6 (acc then gyro), ts 1×N
  ds::write_mat(p,
                {{"imu", ds::MatWriteVar::Kind::real, 4, 6,
                  {0, 0, 9.8, 0.1, 0.2, 0.3, 0, 0, 9.8, 0.1, 0.2, 0.3, 0, 0, 9.8, 0.1, 0.2, 0.3, 0, 0, 9.8, 0.1, 0.2, 0.3}, {}},
                 {"stamp", ds::MatWriteVar::Kind::real, 1, 4, {0.0, 0.005, 0.010, 0.015}, {}},
                 {"m", ds::MatWriteVar::Kind::real, 4, 3, {0.2, 0, -0.4, 0.2, 0, -0.4, 0.2, 0, -0.4, 0.2, 0, -0.4}, {}}},
                ds::MatVersion::v5_compressed);
  ds::RecordingOptions o;
  o.mat_vars = ds::parse_mat_vars("gyr=imu[4:6],acc=imu[1:3],mag=m,t=stamp");
  o.mag_unit = ds::MagUnit::gauss;
  const auto r = ds::read_recording(p, o);
  ASSERT_EQ(r.series.size(), 4u);
  EXPECT_DOUBLE_EQ(r.series.gyr_b[2].z(), 0.3);
  EXPECT_DOUBLE_EQ(r.series.acc_b[1].z(), 9.8);
  EXPECT_TRUE(r.series.has_mag);
  EXPECT_NEAR(r.series.mag_b[0].z(), -40.0, 1e-12);
  EXPECT_NEAR(r.series.fs_hz, 200.0, 1e-6);

  ds::RecordingOptions no_t;
  no_t.mat_vars = ds::parse_mat_vars("gyr=imu[4:6],acc=imu[1:3]");
  expect_error([&] { (void)ds::read_generic_mat(p, no_t); }, p.string(), "no time variable");
  no_t.fs_hz = 50.0;
  const auto r2 = ds::read_generic_mat(p, no_t);
  EXPECT_DOUBLE_EQ(r2.series.t_s[2], 0.04);
  EXPECT_FALSE(r2.series.has_mag);

  ds::RecordingOptions bad;
  bad.mat_vars = ds::parse_mat_vars("gyr=imu[5:7],acc=imu[1:3],t=stamp");
  expect_error([&] { (void)ds::read_generic_mat(p, bad); }, p.string() + ": variable \"imu\"", "shape 4x6: columns 5..7 do not exist");
  bad.mat_vars = ds::parse_mat_vars("gyr=gyro_missing,acc=imu[1:3],t=stamp");
  expect_error([&] { (void)ds::read_generic_mat(p, bad); }, p.string() + ": variable \"gyro_missing\" not found", "imu");
  bad.mat_vars = ds::parse_mat_vars("gyr=imu,acc=imu[1:3],t=stamp");
  expect_error([&] { (void)ds::read_generic_mat(p, bad); }, p.string() + ": variable \"imu\"", "shape 4x6, expected Nx3");
  fs::remove(p);
}

TEST(GenericMat, UsualNamesAreFoundWithoutMatVars) {
  ds::RecordingOptions o;
  o.fs_hz = 100.0;
  const auto r = ds::read_generic_mat(fixture("small_v73.mat"), o);
  EXPECT_EQ(r.series.size(), 4u);
  EXPECT_TRUE(r.series.has_mag);
  EXPECT_DOUBLE_EQ(r.series.acc_b[0].z(), 9.81);
}

TEST(GenericMat, MatVarsSpecRejectsMalformedItems) {
  expect_error([] { (void)ds::parse_mat_vars("gyr"); }, "\"gyr\"", "ROLE=VARIABLE");
  expect_error([] { (void)ds::parse_mat_vars("foo=x"); }, "unknown role \"foo\"", "gyr, acc, mag, t, temp");
  expect_error([] { (void)ds::parse_mat_vars("gyr=a,gyr=b"); }, "\"gyr\"", "twice");
  EXPECT_EQ(ds::parse_mat_vars("").size(), 0u);
}
