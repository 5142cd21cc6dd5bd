// Which space each continuous tuner searches, as the engine records it in config.resolved.toml:
// log10 for a real parameter whose bounds are positive and span two decades, linear otherwise and
// for every integer parameter (docs/studies/orientation.md#search-space).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/engine/files.hpp"
#include "experiments/engine/runner.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

// L spans two decades but is an integer; lambda is positive but spans less than one.
const char* kConfig = R"(name = "tuner_space"
study = "orientation"
trials = 1
master_seed = 7
[source]
kind = "synth"
scenario = "limb_pitch"
fs_hz = 40.0
duration_s = 12.0
preset = "thesis_white"
[metric]
name = "rmse_deg"
warmup_s = 7.5
[[algorithm]]
name = "nlms"
label = "NLMS"
grid = { L = [2], mu = [0.1] }
tuner = "anms"
tune = ["L", "mu"]
bounds = { L = [1, 200], mu = [0.001, 10.0] }
[[algorithm]]
name = "rls"
label = "RLS"
grid = { L = [1], lambda = [0.99], delta = [1.0] }
tuner = "subplex"
tune = ["lambda", "delta"]
bounds = { lambda = [0.9, 1.0], delta = [0.001, 1000.0] }
)";

TEST(TunerSpace, IntegerAndNarrowParametersStayLinearScalesAreLog10) {
  const fs::path dir = fs::temp_directory_path() / "imubench_tuner_space";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tuner_space.toml") << kConfig;
  RunOptions o;
  o.out = (dir / "run").string();
  o.quiet = true;
  const std::string resolved = read_file(fs::path(run_experiment((dir / "tuner_space.toml").string(), o)) / "config.resolved.toml");
  EXPECT_NE(resolved.find("# NLMS (anms): { L = \"linear\", mu = \"log10\" }"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("# RLS (subplex): { lambda = \"linear\", delta = \"log10\" }"), std::string::npos) << resolved;
}

}  // namespace
