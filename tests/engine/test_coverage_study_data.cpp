// calib_coverage (docs/studies/calibration.md#coverage-check): the ROC run over the real bases is deterministic for any
// thread count, and its outputs (thresholds file, ROC curve, T6 table) are consistent.
#include <gtest/gtest.h>

#include <filesystem>

#include "experiments/engine/coverage_thresholds.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/runner.hpp"
#include "support/test_support.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

std::string run(const std::string& name, int threads) {
  RunOptions o;
  o.out = (fs::temp_directory_path() / ("imubench_cov_" + name)).string();
  fs::remove_all(o.out);
  o.threads = threads;
  o.quick = true;
  o.trials = 6;
  o.quiet = true;
  return run_experiment(std::string(IMUBENCH_SOURCE_DIR) + "/experiments/configs/thesis/calib_coverage.toml", o);
}

TEST(CoverageStudy, ThresholdsAndTrialsAreByteIdenticalForOneAndTwoThreads) {
  IMUBENCH_REQUIRE_DATA("calibration/sunsided-sphere");
  IMUBENCH_REQUIRE_DATA("calibration/ck-tumble/acc_mag_log.csv");
  const fs::path a = run("t1", 1), b = run("t2", 2);
  EXPECT_EQ(read_file(a / "trials.csv"), read_file(b / "trials.csv"));
  EXPECT_EQ(read_file(a / "coverage_thresholds.toml"), read_file(b / "coverage_thresholds.toml"));
  EXPECT_EQ(read_file(a / "tables" / "calib_coverage.csv"), read_file(b / "tables" / "calib_coverage.csv"));
  EXPECT_TRUE(fs::exists(a / "roc.csv"));
  // The table and the thresholds are published together (`imubench apply` reads the published copy).
  EXPECT_EQ(read_file(a / "tables" / "calib_coverage_thresholds.toml"), read_file(a / "coverage_thresholds.toml"));
  for (const char* f : {"calib_coverage.csv,thesis", "calib_coverage.md,thesis", "calib_coverage_thresholds.toml,thesis"})
    EXPECT_NE(read_file(a / "tables" / "publish.csv").find(f), std::string::npos) << f;
  // Every written bucket loads back, sorted, with a threshold inside the 8000-bin grid.
  const auto buckets = load_coverage_thresholds((a / "coverage_thresholds.toml").string());
  for (std::size_t i = 0; i < buckets.size(); ++i) {
    EXPECT_GT(buckets[i].second, 0.0);
    EXPECT_LE(buckets[i].second, 8000.0);
    if (i) {
      EXPECT_LT(buckets[i - 1].first, buckets[i].first);
    }
  }
}

}  // namespace
