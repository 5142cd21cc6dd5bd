// `start = { P = "LABEL.Q" }`: a continuous tuner starts from an earlier row's tuned optimum on the
// same work item (docs/studies/orientation.md#starts-from-another-row, G-KF from (α_KF, α_KF)), and
// fails with a status saying why when that value is outside its bounds or the earlier row has no
// optimum.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/runner.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

// "KF from KF" has a one-point grid at the lower bound, far from KF's optimum: only the start can
// bring its tuned result to KF's. "KF narrow" cannot hold KF's optimum; "KF from narrow" reads a
// row that fails.
const char* kConfig = R"(name = "tuned_start"
study = "orientation"
trials = 3
master_seed = 20141001
[source]
kind = "synth"
scenario = "limb_pitch"
fs_hz = 40.0
duration_s = 20.0
preset = "thesis_white"
[metric]
name = "rmse_deg"
warmup_s = 7.5
[[algorithm]]
name = "kf"
label = "KF"
grid = { alpha = { logspace = [0.0, 3.0, 4] } }
tuner = "anms"
tune = ["alpha"]
bounds = { alpha = [0.1, 10000.0] }
[[algorithm]]
name = "kf"
label = "KF from KF"
grid = { alpha = [0.1] }
tuner = "anms"
tune = ["alpha"]
bounds = { alpha = [0.1, 10000.0] }
start = { alpha = "KF.alpha" }
[[algorithm]]
name = "kf"
label = "KF narrow"
grid = { alpha = [0.1] }
tuner = "anms"
tune = ["alpha"]
bounds = { alpha = [0.1, 0.2] }
start = { alpha = "KF.alpha" }
[[algorithm]]
name = "kf"
label = "KF from narrow"
grid = { alpha = [0.1] }
tuner = "anms"
tune = ["alpha"]
bounds = { alpha = [0.1, 10000.0] }
start = { alpha = "KF narrow.alpha" }
)";

struct Tuned {
  double value = NAN, alpha = NAN;
  std::string status;
};

/// Runs kConfig; returns the run folder.
fs::path run(const std::string& name, int threads) {
  const fs::path dir = fs::temp_directory_path() / ("imubench_tuned_start_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "tuned_start.toml";
  std::ofstream(cfg) << kConfig;
  RunOptions o;
  o.out = (dir / "run").string();
  o.threads = threads;
  o.quiet = true;
  return run_experiment(cfg.string(), o);
}

/// label -> the tuned rows in item order. Each test runs in its own folder (named after it): ctest
/// runs the tests of this file as parallel processes.
std::map<std::string, std::vector<Tuned>> run_tuned() {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const CsvTable t = read_csv_file((run(test, 2) / "trials.csv").string());
  const int c_label = t.column("label"), c_stage = t.column("stage"), c_params = t.column("params"), c_value = t.column("value"),
            c_status = t.column("status");
  std::map<std::string, std::vector<Tuned>> out;
  for (const auto& r : t.rows) {
    if (r[c_stage] != "tuned") continue;
    Tuned x;
    x.value = std::stod(r[c_value]);
    const auto p = r[c_params].find("alpha=");
    if (p != std::string::npos) x.alpha = std::stod(r[c_params].substr(p + 6));
    x.status = r[c_status];
    out[r[c_label]].push_back(x);
  }
  return out;
}

TEST(TunedStart, RowStartsFromTheEarlierRowsOptimumNeverWorseAndWithin1Percent) {
  const auto rows = run_tuned();
  const auto& kf = rows.at("KF");
  const auto& from = rows.at("KF from KF");
  ASSERT_EQ(kf.size(), 3u);
  ASSERT_EQ(from.size(), 3u);
  for (std::size_t i = 0; i < kf.size(); ++i) {
    ASSERT_TRUE(std::isfinite(kf[i].value)) << kf[i].status;
    ASSERT_GT(kf[i].alpha, 1.0) << "the test needs KF's optimum far from the other row's grid point 0.1";
    // anms never leaves its best vertex, and its start is KF's optimum: the same value or lower.
    EXPECT_LE(from[i].value, kf[i].value) << "item " << i;
    EXPECT_NEAR(from[i].alpha / kf[i].alpha, 1.0, 0.01) << "item " << i;
  }
}

TEST(TunedStart, StartOutsideTheBoundsFailsThatRowWithAStatus) {
  const auto rows = run_tuned();
  for (const auto& x : rows.at("KF narrow")) {
    EXPECT_EQ(x.status, "failed:start_out_of_bounds");
    EXPECT_TRUE(std::isnan(x.value));
    EXPECT_GT(x.alpha, 0.2) << "the refused start (KF's optimum) is what the row shows";
  }
  for (const auto& x : rows.at("KF from narrow")) {
    EXPECT_EQ(x.status, "failed:start_row_failed");
    EXPECT_TRUE(std::isnan(x.value));
  }
}

TEST(TunedStart, TrialsCsvIsByteIdenticalForOneAndTwoThreads) {
  const std::string a = read_file(run("t1", 1) / "trials.csv"), b = read_file(run("t2", 2) / "trials.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

}  // namespace
