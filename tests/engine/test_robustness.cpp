// Issue 16's engine reproducers that are not about the run folder: a metric with no scored sample
// (1), unbounded or ill-formed configs (8), and the engine's silent or vague failures (11): every
// one is a clear status or an error naming FILE:LINE and the key, before any allocation or trial.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/table_writers.hpp"
#include "experiments/workspace/workspace.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

const std::string kConfig = std::string(IMUBENCH_SOURCE_DIR) + "/tests/configs/determinism.toml";

std::string with(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

/// The error of validating and planning a config text ("" when it is accepted).
std::string error_of(const std::string& text) {
  try {
    make_plan(parse_config(text, "cfg.toml"), imubench::Workspace::current());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// ---- reproducer 1: zero residuals reached Ceres (abort, exit 134); other tuners said "diverged"

TEST(Robustness, AMetricWithNoScoredSampleIsNoSamplesForEveryTuner) {
  const fs::path dir = fs::temp_directory_path() / ("imubench_nosamples_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* tuner : {"gauss_newton", "lm", "anms", "bobyqa", "nelder_mead", "subplex", "anms_gao_han"}) {
    std::string cfg = with(read_file(kConfig), "warmup_s = 7.5", "warmup_s = 100.0");  // the signals last 20 s
    cfg = with(cfg, "tuner = \"anms\"", std::string("tuner = \"") + tuner + "\"");
    if (std::string(tuner) == "anms_gao_han") cfg = with(cfg, "bounds = { alpha = [0.1, 10000.0] }", "");
    cfg = with(cfg, "trials = 6", "trials = 2");
    const fs::path file = dir / (std::string(tuner) + ".toml");
    std::ofstream(file) << cfg;
    RunOptions o;
    o.out = (dir / tuner).string();
    o.quiet = true;
    run_experiment(file.string(), o);
    const CsvTable t = read_csv_file((dir / tuner / "trials.csv").string());
    ASSERT_FALSE(t.rows.empty());
    for (const auto& r : t.rows) EXPECT_EQ(r[t.column("status")], "failed:no_samples") << tuner << " " << r[t.column("stage")];
  }
  fs::remove_all(dir);
}

// ---- reproducer 8: unbounded configs grew memory until killed; inf bounds an undefined cast

TEST(Robustness, UnboundedGridsAndSweepsAreRefusedBeforeAllocation) {
  const std::string base = read_file(kConfig);
  const std::string grid = "grid = { alpha = { logspace = [0.0, 3.0, 7] } }";
  const std::vector<std::pair<std::string, std::string>> bad{
      {grid, "grid = { alpha = { logspace = [0, 3, 100000000] } }"},
      {grid, "grid = { alpha = { range = [1.0, nan, 1.0] } }"},
      {grid, "grid = { alpha = { range = [1.0, inf, 1.0] } }"},
      {grid, "grid = { alpha = { linspace = [1.0, inf, 5] } }"},
      {grid, "grid = { alpha = { linspace = [1, 2, 3000] }, beta = { linspace = [1, 2, 3000] }, gamma = { linspace = [1, 2, 3000] } }"}};
  for (const auto& [from, to] : bad) {
    const std::string e = error_of(with(base, from, to));
    EXPECT_NE(e.find("cfg.toml:"), std::string::npos) << to << ": " << e;
    EXPECT_NE(e.find("algorithm[0].grid"), std::string::npos) << to << ": " << e;
  }
  std::string sweeps;  // ten 10-value sweeps: 1e10 source cells
  for (int k = 0; k < 10; ++k)
    sweeps += "[[sweep]]\nkey = \"fs_hz\"\nvalues = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0]\n";
  const std::string e = error_of(with(base, "[metric]", sweeps + "[metric]"));
  EXPECT_NE(e.find("cfg.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("sweep"), std::string::npos) << e;
}

TEST(Robustness, SweepsOverADatasetAndUnknownSourceKeysAreRefused) {
  const std::string dataset = R"(study = "orientation"
[source]
kind = "dataset"
dataset = "wagyromag_rig"
[[sweep]]
key = "source.recordings"
values = [["pitch_fast_slow_01"], ["pitch_fast_slow_02"]]
[[algorithm]]
name = "kf"
)";
  std::string e;
  try {
    parse_config(dataset, "cfg.toml");
  } catch (const ConfigError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("cfg.toml:6"), std::string::npos) << e;
  e = error_of(with(read_file(kConfig), "preset = \"thesis_white\"", "preset = \"thesis_white\"\nbogus = 1"));
  EXPECT_NE(e.find("source.bogus"), std::string::npos) << e;
  EXPECT_NE(e.find("cfg.toml:"), std::string::npos) << e;
}

// ---- reproducer 11: [quick] validated only with --quick; a missing reference after the whole run

TEST(Robustness, QuickOverridesAndTableReferencesAreCheckedBeforeAnyTrial) {
  const std::string base = read_file(kConfig);
  std::string e = error_of(with(base, "[quick]\ntrials = 2", "[quick]\ntrials = 0"));
  EXPECT_NE(e.find("quick.trials"), std::string::npos) << e;
  e = error_of(with(base, "[quick]\ntrials = 2", "[quick]\nbogus = 2"));
  EXPECT_NE(e.find("quick.bogus"), std::string::npos) << e;
  e = error_of(with(base, "publish = \"beyond\"", "publish = \"beyond\"\nreference = \"no_such_table\""));
  EXPECT_NE(e.find("table[0].reference"), std::string::npos) << e;
  e = error_of(with(base, "stem = \"smoke\"", "stem = \"../../x\""));
  EXPECT_NE(e.find("table[0].stem"), std::string::npos) << e;
  for (const char* v : {"nan", "inf", "-1.0"}) {  // the campaign (tests/campaign) found nan and inf accepted
    e = error_of(with(base, "warmup_s = 7.5", std::string("warmup_s = ") + v));
    EXPECT_NE(e.find("metric.warmup_s: must be a finite number >= 0"), std::string::npos) << v << ": " << e;
  }
  e = error_of(with(base, "name = \"rmse_deg\"", "name = \"rmse_deg\"\nbogus = 1"));
  EXPECT_NE(e.find("cfg.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("metric.bogus"), std::string::npos) << e;
}

TEST(Robustness, TexEscapesEveryCharacterLatexGivesAMeaning) {
  EXPECT_EQ(tex_escape("a_b%c&d#e$f{g}h\\i~j^k"), "a\\_b\\%c\\&d\\#e\\$f\\{g\\}h\\textbackslash{}i\\textasciitilde{}j\\textasciicircum{}k");
}

}  // namespace
