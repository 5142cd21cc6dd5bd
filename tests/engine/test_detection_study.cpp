// The detection study's TAGP refinement (spec-detection §3): the fsd/ltsd TAGP threshold is refined
// by ±2, ±1, ±0.5 dB about the grid's choice in a second pass over the items.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/study.hpp"
#include "experiments/engine/summary.hpp"

namespace fs = std::filesystem;
using namespace imubench::engine;

namespace {

const std::string kConfig = std::string(IMUBENCH_SOURCE_DIR) + "/tests/configs/detect_tiny.toml";

/// summary.csv's tagp rows: label -> quantity -> mean.
std::map<std::string, std::map<std::string, double>> tagp(const fs::path& run) {
  const CsvTable t = read_csv_file((run / "summary.csv").string());
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& r : t.rows)
    if (r[t.column("stat")] == "tagp") out[r[t.column("label")]][r[t.column("quantity")]] = std::stod(r[t.column("mean")]);
  return out;
}

TEST(DetectionStudy, RefinedTagpThresholdIsOnTheHalfDbLatticeAndBeatsTheGrids) {
  RunOptions o;
  o.out = (fs::temp_directory_path() / "imubench_detect_tiny").string();
  fs::remove_all(o.out);
  o.quiet = true;
  const fs::path run = run_experiment(kConfig, o);
  const auto refined = tagp(run);
  // The same run summarised without a source: the grid's TAGP, no refinement.
  const ExperimentConfig cfg = load_config(kConfig, {});
  auto study = make_study(cfg);
  Source source(cfg);
  study->prepare(source, cfg.algorithms);
  ExperimentConfig c2 = cfg;
  c2.metric = study->default_metric();
  c2.trials = source.trials();
  write_summary_and_tables(run, c2, *study, nullptr);
  const auto coarse = tagp(run);

  const double t_grid = coarse.at("FSD-ACC").at("param:threshold"), t_ref = refined.at("FSD-ACC").at("param:threshold");
  EXPECT_EQ(std::fmod(t_grid, 4.0), 0.0) << "the grid's TAGP is a coarse threshold";
  EXPECT_NE(t_ref, t_grid) << "on these six seeded signals the search moves the threshold (4 -> 3 dB)";
  EXPECT_LE(std::abs(t_ref - t_grid), 3.5);
  EXPECT_EQ(std::fmod(t_ref - t_grid, 0.5), 0.0);
  EXPECT_GT(refined.at("FSD-ACC").at("accuracy"), coarse.at("FSD-ACC").at("accuracy"));
  EXPECT_EQ(refined.at("FSD-ACC").at("param:window"), coarse.at("FSD-ACC").at("param:window"));
  // A threshold-free detector's TAGP is the grid's, refined or not.
  EXPECT_EQ(refined.at("AMVD").at("accuracy"), coarse.at("AMVD").at("accuracy"));
  EXPECT_EQ(refined.at("AMVD").at("param:threshold"), coarse.at("AMVD").at("param:threshold"));
}

}  // namespace
