// Config validation: every error names the file, the line and the key path, before any trial.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/engine/config.hpp"
#include "experiments/engine/runner.hpp"

using namespace imubench::engine;

namespace {

const char* kGood = R"(study = "orientation"
trials = 3
master_seed = 7
[source]
kind = "synth"
scenario = "limb_pitch"
[[algorithm]]
name = "kf"
grid = { alpha = { logspace = [0.0, 2.0, 3] } }
)";

std::string error_of(const std::string& text) {
  try {
    parse_config(text, "cfg.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(Config, GoodConfigParsesWithItsGrid) {
  const ExperimentConfig c = parse_config(kGood, "cfg.toml");
  ASSERT_EQ(c.algorithms.size(), 1u);
  EXPECT_EQ(c.algorithms[0].grid_size(), 3u);
  EXPECT_DOUBLE_EQ(std::get<double>(c.algorithms[0].grid_point(2).at("alpha")), 100.0);
  EXPECT_EQ(c.trials, 3u);
}

TEST(Config, UnknownTopLevelKeyNamesFileLineAndKey) {
  const auto e = error_of("bogus = 1\n" + std::string(kGood));
  EXPECT_EQ(e.rfind("cfg.toml:1: bogus: unknown key", 0), 0u) << e;
}

TEST(Config, WrongTypeNamesTheKey) {
  const auto e = error_of(replace(kGood, "trials = 3", "trials = \"three\""));
  EXPECT_NE(e.find("cfg.toml:2: trials: must be an integer"), std::string::npos) << e;
}

TEST(Config, OutOfRangeValueNamesTheKey) {
  const auto e = error_of(replace(kGood, "trials = 3", "trials = 0"));
  EXPECT_NE(e.find("trials: = 0 is out of range"), std::string::npos) << e;
}

TEST(Config, UnknownAlgorithmNamesTheEntry) {
  const auto e = error_of(replace(kGood, "name = \"kf\"", "name = \"kallman\""));
  EXPECT_NE(e.find("cfg.toml:8: algorithm[0].name: unknown algorithm 'kallman'"), std::string::npos) << e;
}

TEST(Config, UnknownParameterNamesTheGridKey) {
  const auto e = error_of(replace(kGood, "alpha = {", "alfa = {"));
  EXPECT_NE(e.find("cfg.toml:9: algorithm[0].grid: kf: unknown parameter 'alfa'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown parameter 'alfa'"), std::string::npos) << e;
}

TEST(Config, OutOfRangeParameterValueIsRejected) {
  const auto e = error_of(replace(kGood, "logspace = [0.0, 2.0, 3]", "values = [-1.0]"));
  EXPECT_NE(e.find("algorithm[0].grid: parameter 'alpha' = -1 is out of range"), std::string::npos) << e;
}

TEST(Config, UnknownTunerIsRejected) {
  const auto e = error_of(std::string(kGood) + "tuner = \"simplex\"\ntune = [\"alpha\"]\n");
  EXPECT_NE(e.find("algorithm[0].tuner: unknown tuner 'simplex'"), std::string::npos) << e;
}

TEST(Config, ContinuousTunerNeedsANumericParameter) {
  const auto e = error_of(std::string(kGood) + "tuner = \"anms\"\ntune = [\"form\"]\n");
  EXPECT_NE(e.find("algorithm[0].tune: 'form' is not a numeric parameter of kf"), std::string::npos) << e;
}

TEST(Config, TunerBoundsOutsideTheParameterRangeAreRejected) {
  const auto e = error_of(std::string(kGood) + "tuner = \"anms\"\ntune = [\"alpha\"]\nbounds = { alpha = [-1.0, 10.0] }\n");
  EXPECT_NE(e.find("algorithm[0].bounds.alpha: must satisfy lo < hi inside"), std::string::npos) << e;
}

TEST(Config, BadGridSpecNamesTheAxis) {
  const auto e = error_of(replace(kGood, "logspace = [0.0, 2.0, 3]", "logspace = [0.0, 2.0]"));
  EXPECT_NE(e.find("algorithm[0].grid.alpha.logspace: must be [a, b, n]"), std::string::npos) << e;
}

TEST(Config, StudyIsRequired) {
  const auto e = error_of(replace(kGood, "study = \"orientation\"\n", ""));
  EXPECT_NE(e.find("study: required key is missing"), std::string::npos) << e;
}

TEST(Config, TomlSyntaxErrorNamesTheLine) {
  const auto e = error_of(replace(kGood, "trials = 3", "trials = = 3"));
  EXPECT_EQ(e.rfind("cfg.toml:2: TOML syntax error", 0), 0u) << e;
}

TEST(Config, SweepMultipliesSourceCellsAndLabelsThem) {
  const auto c = parse_config(std::string(kGood) + "[[sweep]]\nkey = \"synth.limb_pitch.intensity\"\nvalues = [\"low\", \"high\"]\n", "cfg.toml");
  ASSERT_EQ(c.cells.size(), 2u);
  EXPECT_EQ(c.cells[1].label, "intensity=high");
  EXPECT_EQ(std::string(*c.cells[1].synth["limb_pitch"]["intensity"].value<std::string>()), "high");
}

TEST(Config, QuickOverridesTrialsAndGridStride) {
  const std::string text = std::string(kGood) + "[quick]\ntrials = 1\ngrid_stride = 2\n";
  LoadOptions q;
  q.quick = true;
  const auto c = parse_config(text, "cfg.toml", q);
  EXPECT_EQ(c.trials, 1u);
  EXPECT_EQ(c.algorithms[0].grid_size(), 2u);  // values 0 and 2 of 3
}

TEST(Config, SynthKeysAreValidatedBeforeAnyTrial) {
  RunOptions o;
  o.out = (std::filesystem::temp_directory_path() / "imubench_cfg_synth").string();
  o.quiet = true;
  const std::string path = (std::filesystem::temp_directory_path() / "imubench_bad_synth.toml").string();
  {
    std::ofstream f(path);
    f << kGood << "[synth.limb_pitch]\nradius_meters = 0.3\n";
  }
  try {
    run_experiment(path, o);
    FAIL() << "an unknown synth key was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("radius_meters"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(o.out) / "items" / "000000.csv"));
}

}  // namespace
