// The calibration study through the whole engine (tests/configs/calib_tiny.toml, 2 trials): on clean
// six-position sets ferraris1995 scores ~0 g in every column, and a method that refuses its input
// is written as failed with its reason, never as a number. Also the [metric] validation messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/study.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

const std::string kConfig = std::string(IMUBENCH_SOURCE_DIR) + "/tests/configs/calib_tiny.toml";

TEST(CalibrationStudy, FerrarisOnCleanDataBelow1e6gAndRefusedMethodFailed) {
  RunOptions o;
  o.out = (fs::temp_directory_path() / "imubench_calib_tiny").string();
  fs::remove_all(o.out);
  o.quiet = true;
  o.threads = 2;
  const std::string dir = run_experiment(kConfig, o);
  const CsvTable t = read_csv_file((fs::path(dir) / "trials.csv").string());
  const int alg = t.column("algorithm"), metric = t.column("metric"), value = t.column("value"), status = t.column("status");
  ASSERT_GE(alg, 0);
  std::size_t ferraris = 0, lotters = 0;
  for (const auto& r : t.rows) {
    if (r[alg] == "ferraris1995") {
      if (r[metric] == "heldout_set_sd") continue;
      ++ferraris;
      EXPECT_EQ(r[status], "ok") << r[metric];
      const double v = std::stod(r[value]);
      EXPECT_LT(v, 1e-6) << r[metric];
      EXPECT_GE(v, 0.0) << r[metric];
    } else if (r[alg] == "lotters1998") {
      ++lotters;
      EXPECT_EQ(r[status], "failed:bad_input");
      EXPECT_EQ(r[value], "nan");
    }
  }
  EXPECT_EQ(ferraris, 2u * 4u);  // 2 trials x (heldout/insample x aligned/raw)
  EXPECT_GE(lotters, 2u);
  // The table counts the failures and shows the thesis's Method 1 beside ferraris1995.
  const CsvTable tab = read_csv_file((fs::path(dir) / "tables" / "calib_tiny.csv").string());
  const int nf = tab.column("n_failed"), th = tab.column("thesis_mean");
  ASSERT_GE(nf, 0);
  ASSERT_EQ(tab.rows.size(), 2u);
  EXPECT_EQ(tab.rows[0][static_cast<std::size_t>(th)], "0.0092");
  EXPECT_EQ(tab.rows[1][static_cast<std::size_t>(nf)], "2");
}

std::string config_with(const std::string& metric_block) {
  return "name = \"x\"\nstudy = \"calibration\"\ntrials = 1\n[source]\nkind = \"synth\"\nscenario = \"calib_six_position\"\n" +
         metric_block + "\n[[algorithm]]\nname = \"ferraris1995\"\n";
}

TEST(CalibrationStudy, MetricOptionErrorsNameTheKey) {
  auto msg = [](const std::string& text) {
    try {
      const ExperimentConfig cfg = parse_config(text, "t.toml");
      make_study(cfg, {});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg(config_with("[metric]\nname = \"heldout_aligned\"\nscor = \"norm\"")).find("metric.scor: unknown key"),
            std::string::npos);
  EXPECT_NE(msg(config_with("[metric]\nscore = \"nrm\"")).find("metric.score: 'nrm' is not one of"), std::string::npos);
  EXPECT_NE(msg(config_with("[metric]\nacc6_metric = 3")).find("metric.acc6_metric: must be a string"), std::string::npos);
  EXPECT_NE(msg(config_with("[metric]\nfolds = 1")).find("metric.folds"), std::string::npos);
  EXPECT_NE(msg(config_with("[metric]\nref_norm = -1.0")).find("metric.ref_norm"), std::string::npos);
  EXPECT_NE(msg(config_with("[metric]\nname = \"rmse_deg\"")).find("not a calibration metric"), std::string::npos);
  EXPECT_EQ(msg(config_with("[metric]\nname = \"heldout\"\nsensor = \"acc\"")), "no error");
}

}  // namespace
