// The calibration study through the whole engine (tests/configs/calib_tiny.toml, 2 trials): on clean
// six-position sets ferraris1995 scores ~0 g in every column, and a method that refuses its input
// is written as failed with its reason, never as a number. Also the [metric] validation messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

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

// The gyroscope procedures through the engine (docs/calibration-gyro.md) on two sessions with a
// 10 degC ramp: the bias is scored at each sample's temperature (gyro_temp_bias's b(T) beats the
// pose mean, where both once scored the same intercept), the even turns are held out (the
// known-angle fit sees 6 of the 12 turns about a body axis: asking for 7 fails), and the
// magnetometer-aided fit with b(T) beats the one that takes its bias from the initial rest.
TEST(CalibrationStudy, GyroProceduresAreScoredOnHeldOutTurnsWithTheBiasAtEachSampleTemperature) {
  const fs::path dir = fs::temp_directory_path() / "imubench_calib_gyro_tiny";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "calib_gyro_tiny.toml";
  std::ofstream(cfg) << R"(name = "calib_gyro_tiny"
study = "calibration"
trials = 2
master_seed = 3
[source]
kind = "synth"
scenario = "calib_gyro_rotations"
preset = "calib_thesis"
output_units = "si"
[synth.calib_gyro_rotations]
sets = 1
mode = "all"
lead_rest_s = 20.0
rest_pose = true
n_poses = 14
hold_s = 2.0
turn_deg = 360.0
n_turns = 4
[synth.temperature]
temp_ramp_c = 10.0
[metric]
name = "turn_err_deg"
sensor = "gyr"
aiding = "camps2009"
[[algorithm]]
name = "gyro_known_angle"
label = "known_angle"
[[algorithm]]
name = "gyro_known_angle"
label = "known_angle_7"
params = { min_turns = 7 }
[[algorithm]]
name = "gyro_temp_bias"
label = "temp_bias"
[[algorithm]]
name = "gyro_mag_aided"
label = "mag_aided"
[[algorithm]]
name = "gyro_mag_aided"
label = "mag_aided_bT"
params = { temp_order = 1 }
)";
  RunOptions o;
  o.out = (dir / "run").string();
  o.quiet = true;
  o.threads = 2;
  const std::string out = run_experiment(cfg.string(), o);
  const CsvTable t = read_csv_file((fs::path(out) / "trials.csv").string());
  const int item = t.column("item"), label = t.column("label"), metric = t.column("metric"), value = t.column("value"),
            status = t.column("status");
  std::map<std::string, std::map<std::string, double>> v;  // "label/item" -> metric -> value
  for (const auto& r : t.rows) {
    const std::string key = r[static_cast<std::size_t>(label)] + "/" + r[static_cast<std::size_t>(item)];
    if (r[static_cast<std::size_t>(label)] == "known_angle_7") {
      EXPECT_EQ(r[static_cast<std::size_t>(status)], "failed:too_few_poses");
      continue;
    }
    EXPECT_EQ(r[static_cast<std::size_t>(status)], "ok") << key;
    v[key][r[static_cast<std::size_t>(metric)]] = std::stod(r[static_cast<std::size_t>(value)]);
  }
  for (const char* i : {"0", "1"}) {
    const auto& ka = v["known_angle/" + std::string(i)];
    const auto& tb = v["temp_bias/" + std::string(i)];
    const auto& ma = v["mag_aided/" + std::string(i)];
    const auto& mt = v["mag_aided_bT/" + std::string(i)];
    EXPECT_LT(tb.at("bias_err_dps"), 0.02) << i;
    EXPECT_GT(ka.at("bias_err_dps"), 5.0 * tb.at("bias_err_dps")) << i;
    EXPECT_LT(mt.at("turn_err_deg"), 0.5 * ma.at("turn_err_deg")) << i;
    EXPECT_LT(mt.at("turn_err_deg"), 0.1) << i;
    // Every row scores the same held-out turns: the uncalibrated error is theirs, not the row's.
    EXPECT_EQ(ka.at("turn_err_raw_deg"), mt.at("turn_err_raw_deg")) << i;
    EXPECT_GT(ka.at("turn_err_raw_deg"), ka.at("turn_err_deg")) << i;
  }
}

}  // namespace
