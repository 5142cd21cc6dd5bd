// Inputs that cannot be silently wrong (issue 16, reproducers 9-11): non-finite samples, implausible
// units and rates, --fs against the time column, .mat dimensions and truncation, column mapping,
// delimiters, unit suffixes and time units of the generic reader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/generic_recording.hpp"
#include "experiments/datasets/mat_file.hpp"

namespace ds = imubench::datasets;
namespace fs = std::filesystem;

namespace {

fs::path tmp(const std::string& name) { return fs::path(::testing::TempDir()) / ("imubench_input_" + name); }

fs::path write(const std::string& name, const std::string& text) {
  const auto p = tmp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// A plausible 100 Hz recording at rest: n rows, with row `bad` (0-based) replaced when given.
std::string rest_csv(int n, int bad = -1, const std::string& bad_row = "",
                     const std::string& header = "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z") {
  std::ostringstream s;
  s << header << "\n";
  for (int k = 0; k < n; ++k) {
    if (k == bad)
      s << bad_row << "\n";
    else
      s << k * 0.01 << ",0.01,0.02,-0.01,0.1,0.2,9.8\n";
  }
  return s.str();
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

}  // namespace

TEST(InputChecks, NonFiniteSampleIsAnErrorNamingFileAndLine) {
  const auto p = write("nan.csv", rest_csv(10, 3, "0.03,0.01,nan,0,0,0,9.8"));
  const std::string e = error_of([&] { (void)ds::read_generic_csv(p); });
  EXPECT_HAS(e, p.string() + ":5:");  // header line 1, row k at line k + 2
  EXPECT_HAS(e, "gyr sample is not finite");
  EXPECT_HAS(e, "--nonfinite skip|hold");
  const auto q = write("inf.csv", rest_csv(10, 6, "0.06,0,0,0,0,inf,9.8"));
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(q); }), q.string() + ":8: acc sample is not finite");
}

TEST(InputChecks, NonFiniteSkipDropsTheRowAndHoldRepeatsThePreviousSample) {
  const auto p = write("nan_policy.csv", rest_csv(10, 3, "0.03,0.5,nan,0,0,0,9.8"));
  ds::RecordingOptions o;
  o.nonfinite = ds::NonFinite::skip;
  const auto r = ds::read_generic_csv(p, o);
  EXPECT_EQ(r.series.size(), 9u);
  EXPECT_EQ(r.nonfinite_handled, 1u);
  EXPECT_DOUBLE_EQ(r.series.t_s[3], 0.04);
  std::string all;
  for (const auto& w : r.warnings) all += w + "\n";
  EXPECT_HAS(all, "1 samples with non-finite values dropped");
  o.nonfinite = ds::NonFinite::hold;
  const auto h = ds::read_generic_csv(p, o);
  ASSERT_EQ(h.series.size(), 10u);
  EXPECT_EQ(h.series.gyr_b[3], h.series.gyr_b[2]);
  EXPECT_EQ(h.nonfinite_handled, 1u);
}

TEST(InputChecks, OneSampleNeedsAnExplicitRate) {
  const auto p = write("one.csv", rest_csv(1));
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(p); }), "at least 2 are needed to estimate the sampling rate");
  ds::RecordingOptions o;
  o.fs_hz = 100.0;
  EXPECT_DOUBLE_EQ(ds::read_generic_csv(p, o).series.fs_hz, 100.0);
}

TEST(InputChecks, TimeInMillisecondsIsAnErrorUntilDeclared) {
  std::ostringstream s;
  s << "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n";
  for (int k = 0; k < 20; ++k) s << k * 10 << ",0,0,0,0,0,9.8\n";  // 10 ms steps
  const auto p = write("ms.csv", s.str());
  const std::string e = error_of([&] { (void)ds::read_generic_csv(p); });
  EXPECT_HAS(e, "a rate of 0.1 Hz, outside [1 Hz, 100 kHz]");
  EXPECT_HAS(e, "--time-unit");
  ds::RecordingOptions o;
  o.time_unit = ds::TimeUnit::ms;
  const auto r = ds::read_generic_csv(p, o);
  EXPECT_NEAR(r.series.fs_hz, 100.0, 1e-9);
  EXPECT_NEAR(r.series.t_s[3], 0.03, 1e-15);
  // The same through the header's unit suffix.
  std::string text = s.str();
  text.replace(0, 1, "t_ms");
  EXPECT_NEAR(ds::read_generic_csv(write("t_ms.csv", text)).series.fs_hz, 100.0, 1e-9);
  const auto fast = write("fast.csv", rest_csv(5, -1, "", "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z"));
  o.time_unit = ds::TimeUnit::us;  // 10 ms read as 10 us: 100 kHz is the limit
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(fast, o); }), "outside [1 Hz, 100 kHz]");
}

TEST(InputChecks, FsContradictingTheTimeColumnIsAnError) {
  const auto p = write("fs.csv", rest_csv(20));
  ds::RecordingOptions o;
  o.fs_hz = 50.0;
  const std::string e = error_of([&] { (void)ds::read_generic_csv(p, o); });
  EXPECT_HAS(e, "--fs 50 Hz contradicts the time column");
  EXPECT_HAS(e, "100 Hz");
  o.fs_hz = 101.0;  // within 5 %: the nominal rate
  EXPECT_DOUBLE_EQ(ds::read_generic_csv(p, o).series.fs_hz, 101.0);
}

TEST(InputChecks, DegreesPerSecondReadAsRadiansIsAnError) {
  const auto p = write("dps.csv", rest_csv(20, 7, "0.07,150,0,0,0,0,9.8"));
  const std::string e = error_of([&] { (void)ds::read_generic_csv(p); });
  EXPECT_HAS(e, p.string() + ":9:");
  EXPECT_HAS(e, "|gyr| = 150 rad/s");
  EXPECT_HAS(e, "--gyr-unit dps");
  ds::RecordingOptions o;
  o.gyr_unit = ds::GyrUnit::dps;
  EXPECT_NEAR(ds::read_generic_csv(p, o).series.gyr_b[7].x(), 150 * imubench::kDegToRad, 1e-12);
  ds::RecordingOptions trust;
  trust.check_units = false;
  EXPECT_DOUBLE_EQ(ds::read_generic_csv(p, trust).series.gyr_b[7].x(), 150.0);
}

TEST(InputChecks, AccelerationInGReadAsSiIsAnError) {
  std::ostringstream s;
  s << "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z\n";
  for (int k = 0; k < 20; ++k) s << k * 0.01 << ",0,0,0,0.01,0.02,1.0,0.2,0.0,-0.4\n";  // g and gauss
  const auto p = write("g.csv", s.str());
  std::string e = error_of([&] { (void)ds::read_generic_csv(p); });
  EXPECT_HAS(e, "median |acc| = 1.0");
  EXPECT_HAS(e, "--acc-unit g");
  ds::RecordingOptions o;
  o.acc_unit = ds::AccUnit::g;
  e = error_of([&] { (void)ds::read_generic_csv(p, o); });
  EXPECT_HAS(e, "median |mag| = 0.44");
  EXPECT_HAS(e, "--mag-unit gauss");
  o.mag_unit = ds::MagUnit::gauss;
  const auto r = ds::read_generic_csv(p, o);
  EXPECT_NEAR(r.series.acc_b[0].z(), imubench::kStandardGravity, 1e-12);
  EXPECT_NEAR(r.series.mag_b[0].x(), 20.0, 1e-12);
  // m/s^2 declared as g: 96 m/s^2 at rest.
  ds::RecordingOptions g;
  g.acc_unit = ds::AccUnit::g;
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(write("si_as_g.csv", rest_csv(20)), g); }), "--acc-unit m_s2");
}

TEST(InputChecks, ColumnsDelimiterAndUnitSuffixes) {
  const auto p = write("mapped.csv", "timestamp;gx;gy;gz;ax;ay;az\n0;1;2;3;0;0;1\n0.01;1;2;3;0;0;1\n0.02;1;2;3;0;0;1\n");
  ds::RecordingOptions o;
  o.delimiter = ';';
  o.columns = ds::parse_columns("t=timestamp,gyr_x=gx,gyr_y=gy,gyr_z=gz,acc_x=ax,acc_y=ay,acc_z=az");
  o.gyr_unit = ds::GyrUnit::dps;
  o.acc_unit = ds::AccUnit::g;
  const auto r = ds::read_generic_csv(p, o);
  ASSERT_EQ(r.series.size(), 3u);
  EXPECT_NEAR(r.series.gyr_b[1].z(), 3 * imubench::kDegToRad, 1e-15);
  EXPECT_NEAR(r.series.acc_b[1].z(), imubench::kStandardGravity, 1e-12);
  ds::RecordingOptions plain;
  plain.delimiter = ';';
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(p, plain); }), "missing column \"t\"");
  o.columns["gyr_x"] = "nope";
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(p, o); }), "--columns gyr_x=nope: the header has no column \"nope\"");
  EXPECT_HAS(error_of([] { (void)ds::parse_columns("gyro_x=gx"); }), "unknown role \"gyro_x\"");
  EXPECT_EQ(ds::parse_delimiter("tab"), '\t');
  EXPECT_HAS(error_of([] { (void)ds::parse_delimiter(";;"); }), "one character");

  // Unit suffixes as `correct` writes them; a declared unit must agree.
  const auto s = write("suffix.csv", "t,gyr_x_dps,gyr_y_dps,gyr_z_dps,acc_x_g,acc_y_g,acc_z_g\n0,90,0,0,0,0,1\n0.01,90,0,0,0,0,1\n");
  const auto rs = ds::read_generic_csv(s);
  EXPECT_EQ(rs.gyr_unit, ds::GyrUnit::dps);
  EXPECT_NEAR(rs.series.gyr_b[0].x(), imubench::kPi / 2, 1e-15);
  EXPECT_NEAR(rs.series.acc_b[0].z(), imubench::kStandardGravity, 1e-12);
  ds::RecordingOptions wrong;
  wrong.gyr_unit = ds::GyrUnit::rad_s;
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(s, wrong); }), "--gyr-unit rad_s contradicts the header's unit suffix \"_dps\"");
  const auto mixed = write("mixed.csv", "t,gyr_x_dps,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,1,0,0,0,0,9.8\n0.01,1,0,0,0,0,9.8\n");
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(mixed); }), "the gyr columns carry different units");
}

TEST(InputChecks, OneCsvGrammarForEveryReader) {
  // Blank lines are skipped and the smallest subnormal is a number; C99 hex floats are not.
  const auto p = write("grammar.csv", "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n\n0,5e-324,0,0,0,0,9.8\n\n0.01,0,0,0,0,0,9.8\n");
  const auto r = ds::read_generic_csv(p);
  ASSERT_EQ(r.series.size(), 2u);
  EXPECT_EQ(r.series.gyr_b[0].x(), 5e-324);
  const auto h = write("hex.csv", "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0x1p3,0,0,0,0,9.8\n0.01,0,0,0,0,0,9.8\n");
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_csv(h); }), h.string() + ":2: column \"gyr_x\": non-numeric field \"0x1p3\"");
}

TEST(InputChecks, MatTimeMinusInfinityIsAnError) {
  const auto p = tmp("t_inf.mat");
  const double inf = std::numeric_limits<double>::infinity();
  ds::write_mat(p,
                {{"gyr", ds::MatWriteVar::Kind::real, 3, 3, {0, 0, 0, 0, 0, 0, 0, 0, 0}, {}},
                 {"acc", ds::MatWriteVar::Kind::real, 3, 3, {0, 0, 9.8, 0, 0, 9.8, 0, 0, 9.8}, {}},
                 {"t", ds::MatWriteVar::Kind::real, 3, 1, {-inf, 0.01, 0.02}, {}}},
                ds::MatVersion::v5);
  EXPECT_HAS(error_of([&] { (void)ds::read_generic_mat(p); }), p.string() + ": sample 1 (1-based): time t = -inf is not finite");
}

TEST(InputChecks, MatDimensionsAreCheckedBeforeAllocation) {
  // An uncompressed v5 file whose header is edited to declare 2147483647 x 3 doubles (51.5 GB).
  const auto p = tmp("huge.mat");
  ds::write_mat(p, {{"acc", ds::MatWriteVar::Kind::real, 4, 3, std::vector<double>(12, 1.0), {}}}, ds::MatVersion::v5);
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // miMATRIX at 128: tag (8), array flags (16), dimensions tag (8) then rows, cols as int32.
  const std::size_t rows_at = 128 + 8 + 16 + 8;
  std::int32_t rows = 0;
  std::memcpy(&rows, bytes.data() + rows_at, 4);
  ASSERT_EQ(rows, 4);
  rows = 2147483647;
  std::memcpy(bytes.data() + rows_at, &rows, 4);
  std::ofstream(p, std::ios::binary) << bytes;
  const std::string e = error_of([&] { (void)ds::MatFile(p).matrix("acc"); });
  EXPECT_HAS(e, "variable \"acc\" declares 51539607528 bytes of data, more than the file can hold");
}

TEST(InputChecks, TruncatedV73FileGivesOneMessage) {
  const auto p = tmp("cut_v73.mat");
  ds::write_mat(p, {{"acc", ds::MatWriteVar::Kind::real, 400, 3, std::vector<double>(1200, 1.0), {}}}, ds::MatVersion::v73);
  const auto size = fs::file_size(p);
  fs::resize_file(p, size / 2);
  testing::internal::CaptureStderr();
  const std::string e = error_of([&] { (void)ds::MatFile(p).matrix("acc"); });
  const std::string diag = testing::internal::GetCapturedStderr();
  EXPECT_HAS(e, "truncated MATLAB v7.3 file");
  EXPECT_EQ(diag, "");
}

TEST(InputChecks, CorruptedCompressedStreamNeverGivesNonFiniteRows) {
  // A v5 compressed file with bytes flipped inside its zlib streams: each read is an error or a
  // recording whose every sample is finite (the reproducer gave NaN rows without a word).
  const auto p = tmp("z.mat");
  std::vector<double> gyr, acc, t;
  for (int k = 0; k < 400; ++k) {
    gyr.insert(gyr.end(), {0.01, 0.02, -0.01});
    acc.insert(acc.end(), {0.1, 0.2, 9.8});
    t.push_back(k / 100.0);
  }
  ds::write_mat(p,
                {{"gyr", ds::MatWriteVar::Kind::real, 400, 3, gyr, {}},
                 {"acc", ds::MatWriteVar::Kind::real, 400, 3, acc, {}},
                 {"t", ds::MatWriteVar::Kind::real, 400, 1, t, {}}},
                ds::MatVersion::v5_compressed);
  std::string good;
  {
    std::ifstream in(p, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  int errors = 0;
  for (std::size_t off = 140; off + 8 < good.size(); off += 37) {
    std::string bad = good;
    for (std::size_t i = 0; i < 8; ++i) bad[off + i] = static_cast<char>(bad[off + i] ^ 0x5A);
    const auto q = write("zc.mat", bad);
    try {
      const auto r = ds::read_generic_mat(q);
      for (std::size_t k = 0; k < r.series.size(); ++k)
        ASSERT_TRUE(r.series.gyr_b[k].allFinite() && r.series.acc_b[k].allFinite() && std::isfinite(r.series.t_s[k])) << "offset " << off;
    } catch (const std::exception&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
}
