// matio wrapper: round trips through write_mat in v5, v5-compressed and v7.3, the committed
// fixtures in tests/data, and each error naming the file and the variable.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "experiments/datasets/mat_file.hpp"

namespace ds = imubench::datasets;
namespace fs = std::filesystem;

namespace {
std::string fixture(const std::string& name) { return std::string(IMUBENCH_SOURCE_DIR) + "/tests/data/" + name; }

std::vector<ds::MatWriteVar> sample_vars() {
  ds::MatWriteVar a{"acc", ds::MatWriteVar::Kind::real, 2, 3, {1, 2, 3, 4, 5, 6}, {}};
  ds::MatWriteVar l{"flag", ds::MatWriteVar::Kind::logical, 3, 1, {1, 0, 1}, {}};
  ds::MatWriteVar s{"info", ds::MatWriteVar::Kind::text, 0, 0, {}, "hello mat"};
  ds::MatWriteVar fsv{"fs", ds::MatWriteVar::Kind::real, 1, 1, {200.0}, {}};
  ds::MatWriteVar t{"ts", ds::MatWriteVar::Kind::real, 1, 2, {0.0, 0.005}, {}};
  return {a, l, s, fsv, t};
}

template <typename F>
void expect_error(F&& f, const std::string& a, const std::string& b) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << a << " ... " << b;
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(a), std::string::npos) << m;
    EXPECT_NE(m.find(b), std::string::npos) << m;
  }
}

class MatRoundTrip : public ::testing::TestWithParam<ds::MatVersion> {};
}  // namespace

TEST_P(MatRoundTrip, ReadsBackRowMajorExactly) {
  const fs::path p = fs::path(::testing::TempDir()) / ("imubench_roundtrip_" + std::to_string(static_cast<int>(GetParam())) + ".mat");
  ds::write_mat(p, sample_vars(), GetParam());
  const ds::MatFile f(p);
  EXPECT_EQ(f.version(), GetParam() == ds::MatVersion::v73 ? "7.3" : "5");
  const auto m = f.matrix("acc");
  ASSERT_EQ(m.rows, 2u);
  ASSERT_EQ(m.cols, 3u);
  EXPECT_EQ(m(0, 2), 3.0);
  EXPECT_EQ(m(1, 0), 4.0);
  EXPECT_EQ(f.vector("flag"), (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(f.string("info"), "hello mat");
  EXPECT_EQ(f.scalar("fs"), 200.0);
  EXPECT_EQ(f.vector("ts").size(), 2u);
  const auto vars = f.variables();
  EXPECT_EQ(vars.size(), 5u);
  EXPECT_TRUE(f.has("acc"));
  EXPECT_FALSE(f.has("gyr"));
  fs::remove(p);
}

INSTANTIATE_TEST_SUITE_P(Versions, MatRoundTrip,
                         ::testing::Values(ds::MatVersion::v5, ds::MatVersion::v5_compressed, ds::MatVersion::v73));

TEST(MatFile, TransposesThreeByNWhenAsked) {
  const fs::path p = fs::path(::testing::TempDir()) / "imubench_transpose.mat";
  ds::write_mat(p, {{"g", ds::MatWriteVar::Kind::real, 3, 4, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}, {}}}, ds::MatVersion::v5);
  const ds::MatFile f(p);
  const auto m = f.matrix_cols("g", 3);
  ASSERT_EQ(m.rows, 4u);
  EXPECT_EQ(m(1, 0), 2.0);
  EXPECT_EQ(m(1, 2), 10.0);
  expect_error([&] { (void)f.matrix_cols("g", 3, false); }, p.string() + ": variable \"g\"", "shape 3x4, expected Nx3");
  fs::remove(p);
}

TEST(MatFile, CommittedFixturesReadInEveryVersion) {
  for (const char* name : {"small_v5.mat", "small_v5z.mat", "small_v73.mat"}) {
    const ds::MatFile f(fixture(name));
    const auto m = f.matrix_cols("imu_acc", 3);
    ASSERT_EQ(m.rows, 4u) << name;
    EXPECT_DOUBLE_EQ(m(0, 2), 9.81) << name;
    EXPECT_EQ(f.vector("movement"), (std::vector<double>{0, 1, 1, 0})) << name;
  }
}

TEST(MatFile, ErrorsNameFileAndVariable) {
  const std::string good = fixture("small_v5.mat");
  const ds::MatFile f(good);
  expect_error([&] { (void)f.matrix("nope"); }, good + ": variable \"nope\" not found", "imu_acc");
  expect_error([&] { (void)f.matrix_cols("imu_acc", 5); }, good + ": variable \"imu_acc\"", "shape 4x3, expected Nx5");
  expect_error([&] { (void)f.matrix("info"); }, good + ": variable \"info\"", "class char, expected a numeric or logical array");
  expect_error([&] { (void)f.string("imu_acc"); }, good + ": variable \"imu_acc\"", "expected char");
  expect_error([&] { (void)f.scalar("imu_acc"); }, good + ": variable \"imu_acc\"", "expected a scalar");
  expect_error([&] { (void)f.vector("imu_acc"); }, good + ": variable \"imu_acc\"", "expected a vector");
}

TEST(MatFile, BrokenAndMissingFilesNameThePath) {
  expect_error([] { ds::MatFile f(fixture("missing.mat")); }, fixture("missing.mat"), "file not found");
  expect_error([] { ds::MatFile f(fixture("not_a_mat.mat")); }, fixture("not_a_mat.mat"), "not a readable MATLAB");
  // A truncated file may open (the header is intact) but its variables cannot be read.
  expect_error(
      [] {
        ds::MatFile f(fixture("broken_truncated.mat"));
        (void)f.matrix("imu_acc");
      },
      fixture("broken_truncated.mat"), "truncated MATLAB file");
}
