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
  const auto e = error_of(replace(kGood, "logspace = [0.0, 2.0, 3]", "values = [1e16]"));
  EXPECT_NE(e.find("algorithm[0].grid: parameter 'alpha' = 1e+16 is out of range"), std::string::npos) << e;
  // kf's alpha must be > 0 except in its inmed2014 form: the algorithm says so
  const auto n = error_of(replace(kGood, "logspace = [0.0, 2.0, 3]", "values = [-1.0]"));
  EXPECT_NE(n.find("algorithm[0].grid: parameter 'alpha' = -1"), std::string::npos) << n;
  EXPECT_NE(n.find("must be > 0"), std::string::npos) << n;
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
  const auto e = error_of(std::string(kGood) + "tuner = \"anms\"\ntune = [\"alpha\"]\nbounds = { alpha = [-1e16, 10.0] }\n");
  EXPECT_NE(e.find("algorithm[0].bounds.alpha: must satisfy lo < hi inside"), std::string::npos) << e;
  // inside the range but not a value the algorithm takes (kf's alpha > 0)
  const auto n = error_of(std::string(kGood) + "tuner = \"anms\"\ntune = [\"alpha\"]\nbounds = { alpha = [-1.0, 10.0] }\n");
  EXPECT_NE(n.find("algorithm[0].bounds.alpha: parameter 'alpha' = -1"), std::string::npos) << n;
}

TEST(Config, UnconstrainedTunerTakesNoBounds) {
  const auto e = error_of(std::string(kGood) + "tuner = \"anms_gao_han\"\ntune = [\"alpha\"]\nbounds = { alpha = [1.0, 10.0] }\n");
  EXPECT_NE(e.find("algorithm[0].bounds: tuner anms_gao_han is unconstrained: it takes no bounds"), std::string::npos) << e;
}

TEST(Config, TunerBudgetAndToleranceArePerRow) {
  const auto c =
      parse_config(std::string(kGood) + "tuner = \"anms_gao_han\"\ntune = [\"alpha\"]\nmax_evaluations = 5000\nxtol = 1e-4\n", "cfg.toml");
  EXPECT_EQ(c.algorithms[0].max_evaluations, 5000);
  EXPECT_EQ(c.algorithms[0].xtol, 1e-4);
  const auto e = error_of(std::string(kGood) + "max_evaluations = 10\n");
  EXPECT_NE(e.find("max_evaluations and xtol need a continuous tuner"), std::string::npos) << e;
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

// `start`: a tuned parameter starting from an earlier row's tuned optimum
// (docs/studies/orientation.md#starts-from-another-row).
const char* kStart = R"(study = "orientation"
[source]
kind = "synth"
scenario = "limb_pitch"
[[algorithm]]
name = "kf"
label = "KF"
grid = { alpha = [1.0, 10.0] }
tuner = "anms"
tune = ["alpha"]
bounds = { alpha = [0.01, 1e7] }
[[algorithm]]
name = "kf_dynamic"
label = "G-KF"
grid = { alpha1 = [1.0, 10.0], alpha2 = [1.0, 10.0] }
tuner = "anms"
tune = ["alpha1", "alpha2"]
bounds = { alpha1 = [0.01, 1e8], alpha2 = [0.01, 1e8] }
start = { alpha1 = "KF.alpha", alpha2 = "KF.alpha" }
[[algorithm]]
name = "kf"
label = "KF grid"
grid = { alpha = [1.0, 10.0] }
)";

TEST(ConfigStart, ResolvesEachParameterToTheEarlierRowsTunedParameter) {
  const auto c = parse_config(kStart, "cfg.toml");
  const auto& s = c.algorithms[1].start;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(c.algorithms[1].tune[s[0].param], "alpha1");
  EXPECT_EQ(c.algorithms[1].tune[s[1].param], "alpha2");
  for (const auto& x : s) {
    EXPECT_EQ(x.row, 0u);
    EXPECT_EQ(c.algorithms[0].tune[x.row_param], "alpha");
  }
  EXPECT_TRUE(c.algorithms[0].start.empty());
}

TEST(ConfigStart, UnknownRowNamesFileLineAndKey) {
  const auto e = error_of(replace(kStart, "alpha2 = \"KF.alpha\"", "alpha2 = \"KFX.alpha\""));
  EXPECT_EQ(e.rfind("cfg.toml:19: algorithm[1].start.alpha2: no earlier [[algorithm]] labelled 'KFX'", 0), 0u) << e;
}

TEST(ConfigStart, RowAfterThisOneIsRejected) {
  const auto e = error_of(replace(kStart, "alpha1 = \"KF.alpha\"", "alpha1 = \"KF grid.alpha\""));
  EXPECT_EQ(e.rfind("cfg.toml:19: algorithm[1].start.alpha1: row 'KF grid' is algorithm[2], not before this one", 0), 0u) << e;
}

TEST(ConfigStart, OwnRowIsRejected) {
  const auto e = error_of(replace(kStart, "alpha1 = \"KF.alpha\"", "alpha1 = \"G-KF.alpha2\""));
  EXPECT_NE(e.find("algorithm[1].start.alpha1: row 'G-KF' is algorithm[1], not before this one"), std::string::npos) << e;
}

TEST(ConfigStart, RowWithoutAContinuousTunerIsRejected) {
  std::string text = replace(kStart, "tuner = \"anms\"\ntune = [\"alpha\"]\nbounds = { alpha = [0.01, 1e7] }\n", "");
  const auto e = error_of(text);
  EXPECT_NE(e.find("cfg.toml:16: algorithm[1].start.alpha1: row 'KF' has no continuous tuner"), std::string::npos) << e;
}

TEST(ConfigStart, ParameterTheOtherRowDoesNotTuneIsRejected) {
  const auto e = error_of(replace(kStart, "alpha1 = \"KF.alpha\"", "alpha1 = \"KF.beta\""));
  EXPECT_NE(e.find("algorithm[1].start.alpha1: 'beta' is not a tuned parameter of row 'KF' (tune = [alpha])"), std::string::npos) << e;
}

TEST(ConfigStart, KeyThisRowDoesNotTuneIsHeldAtTheOtherRowsOptimum) {
  const auto c = parse_config(replace(kStart, "alpha2 = \"KF.alpha\"", "beta2 = \"KF.alpha\""), "cfg.toml");
  const auto& s = c.algorithms[1].start;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(s[0].tuned);
  EXPECT_EQ(s[1].name, "beta2");
  EXPECT_FALSE(s[1].tuned);
  EXPECT_EQ(s[1].row, 0u);
}

TEST(ConfigStart, KeyThatIsNoNumericParameterIsRejected) {
  const auto e = error_of(replace(kStart, "alpha2 = \"KF.alpha\"", "detector = \"KF.alpha\""));
  EXPECT_NE(e.find("algorithm[1].start.detector: 'detector' is not a numeric parameter of kf_dynamic"), std::string::npos) << e;
}

TEST(ConfigStart, ValueWithoutALabelAndAParameterIsRejected) {
  const auto e = error_of(replace(kStart, "alpha2 = \"KF.alpha\"", "alpha2 = 3.0"));
  EXPECT_NE(e.find("algorithm[1].start.alpha2: must be \"LABEL.PARAM\""), std::string::npos) << e;
}

TEST(ConfigStart, GridRowCannotHaveAStart) {
  const auto e = error_of(std::string(kStart) + "start = { alpha = \"KF.alpha\" }\n");
  EXPECT_NE(e.find("algorithm[2].start: a start needs a continuous tuner"), std::string::npos) << e;
}

TEST(ConfigStart, ReferencedRowMustRunOnThisRowsCells) {
  std::string text = replace(kStart, "bounds = { alpha = [0.01, 1e7] }\n", "bounds = { alpha = [0.01, 1e7] }\ncells = [\"intensity=low\"]\n");
  text += "[[sweep]]\nkey = \"synth.limb_pitch.intensity\"\nvalues = [\"low\", \"high\"]\n";
  const auto e = error_of(text);
  EXPECT_NE(e.find("algorithm[1].start.alpha1: row 'KF' does not run on source cell 1, this row does"), std::string::npos) << e;
}

}  // namespace
