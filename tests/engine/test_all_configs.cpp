// Every config under experiments/configs/ parses and validates (full and --quick): the TOML schema,
// every grid point, the study's [metric] options and, for synthesized sources, each source cell's
// synth config. A config nobody runs in CI (beyond/) cannot rot unnoticed. Dataset sources need the
// recordings: test_all_configs_data.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "experiments/engine/config.hpp"
#include "experiments/engine/source.hpp"
#include "experiments/engine/study.hpp"

using namespace imubench::engine;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> all_configs() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(IMUBENCH_SOURCE_DIR) / "experiments" / "configs"))
    if (e.is_regular_file() && e.path().extension() == ".toml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

const AlgorithmEntry& entry(const ExperimentConfig& c, const std::string& label) {
  for (const auto& a : c.algorithms)
    if (a.label == label) return a;
  throw std::runtime_error("no entry " + label);
}

std::string cfg_path(const std::string& rel) { return std::string(IMUBENCH_SOURCE_DIR) + "/experiments/configs/" + rel; }

void validate(const std::string& p, bool quick) {
  SCOPED_TRACE(p + (quick ? " --quick" : " (full)"));
  LoadOptions o;
  o.quick = quick;
  ExperimentConfig cfg;
  ASSERT_NO_THROW(cfg = load_config(p, o));
  EXPECT_FALSE(cfg.algorithms.empty());
  NeededRuns needs;  // validation only: the studies read their needed runs' files later
  for (const auto& n : cfg.needs) needs[n] = fs::path("not-run") / n;
  EXPECT_NO_THROW(make_study(cfg, needs));
  if (cfg.source_kind == "synth") {
    EXPECT_NO_THROW(Source{cfg});
  }
}

}  // namespace

TEST(AllConfigs, EveryConfigValidatesFullAndQuick) {
  const auto paths = all_configs();
  ASSERT_GE(paths.size(), 25u) << "expected the thesis and beyond configs under experiments/configs/";
  for (const auto& p : paths) {
    validate(p, true);
    validate(p, false);  // beyond/orient_full's full grid included (RLS at L up to 600: constructors build no state)
  }
}

// The beyond grids are the thesis's full grids (docs/studies/detection.md): fsd/ltsd W in 2..24, 28, 32, 40, 48, 64 x
// H in {1,2,3,4,6,8,12,16,19,24,W-1,W} within [1, W] x 0..40 dB step 0.25; mbcd W 3..24 x 9 lambdas;
// four inputs; the synthetic noise axis 0.5, 1, 2, 4x as four source cells.
TEST(AllConfigs, DetectFullGridsAreTheSpecsExactly) {
  const ExperimentConfig c = load_config(cfg_path("beyond/detect_full_synthetic.toml"));
  std::size_t cells = 0;
  for (int w : {2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 28, 32, 40, 48, 64}) {
    std::set<int> h;
    for (int x : {1, 2, 3, 4, 6, 8, 12, 16, 19, 24, w - 1, w})
      if (x >= 1 && x <= w) h.insert(x);
    cells += h.size();
  }
  for (const std::string det : {"FSD", "LTSD"})
    for (const std::string in : {"ACC", "SUM", "PROD", "GYR"}) {
      const auto& e = entry(c, det + "-" + in);
      EXPECT_EQ(e.grid_size(), cells * 161) << e.label;
      EXPECT_EQ(std::get<std::string>(e.fixed.at("input")), std::string(in == "ACC" ? "acc" : in == "SUM" ? "sum" : in == "PROD" ? "prod" : "gyr"));
    }
  EXPECT_DOUBLE_EQ(std::get<double>(entry(c, "FSD-GYR").grid_point(160).at("threshold")), 40.0);
  for (const std::string in : {"ACC", "SUM", "PROD", "GYR"}) EXPECT_EQ(entry(c, "MBCD-" + in).grid_size(), 22u * 9u);
  ASSERT_EQ(c.cells.size(), 4u);
  EXPECT_EQ(c.cells[0].label, "noise=0.5x");
  EXPECT_EQ(c.cells[3].label, "noise=4x");
  EXPECT_EQ(c.tables.size(), 4u);
}

// The noise axis reaches the synthesizer: trial 0 of the 4x cell has 4x the accelerometer noise of
// the 1x cell during the leading rest (>= 5 s at 40 Hz; the first 3 s are used).
TEST(AllConfigs, DetectFullNoiseCellsScaleTheSensorNoiseTo10Percent) {
  LoadOptions o;
  o.trials = 1;
  const ExperimentConfig c = load_config(cfg_path("beyond/detect_full_synthetic.toml"), o);
  const Source src(c);
  auto rest_sd = [&](std::size_t cell) {
    const auto item = src.load(cell * src.trials());
    const auto& s = item.sets.front();
    const std::size_t n = static_cast<std::size_t>(3.0 * s.fs_hz);
    double sd = 0.0;
    for (int ax = 0; ax < 3; ++ax) {
      double m = 0.0, v = 0.0;
      for (std::size_t k = 0; k < n; ++k) m += s.acc_b[k][ax] / static_cast<double>(n);
      for (std::size_t k = 0; k < n; ++k) v += (s.acc_b[k][ax] - m) * (s.acc_b[k][ax] - m) / static_cast<double>(n - 1);
      sd += std::sqrt(v) / 3.0;
    }
    return sd;
  };
  const double s1 = rest_sd(1), s4 = rest_sd(3), s05 = rest_sd(0);
  EXPECT_NEAR(s1 / 9.80665, 0.01, 0.002);  // thesis_white: 0.01 g at 40 Hz
  EXPECT_NEAR(s4 / s1, 4.0, 0.4);
  EXPECT_NEAR(s05 / s1, 0.5, 0.05);
}
