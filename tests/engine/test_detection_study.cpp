// The detection study's TAGP refinement (docs/studies/detection.md): the fsd/ltsd TAGP threshold is refined
// by ±2, ±1, ±0.5 dB about the grid's choice in a second pass over the items.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/source.hpp"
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
  // The same run summarised without the refinement: the grid's TAGP.
  const auto plan = make_plan(load_config(kConfig, {}), imubench::Workspace::current());
  run_stages(*plan, StudyStage::At::before_items, run);
  write_summary_csv(run, summarise(*plan, run, false));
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

// Held out (split = half) refines the threshold on the tuning half and scores the other half: the
// study's answer equals a direct evaluation of the detector at the refined threshold.
TEST(DetectionStudy, HeldOutRefinementTunesOnOneHalfAndScoresTheOtherTo1e15) {
  const auto plan = make_plan(load_config(kConfig, {}), imubench::Workspace::current());
  run_stages(*plan, StudyStage::At::before_items, "");
  const ExperimentConfig& cfg = plan->cfg;
  const Source& source = *plan->source;
  Study* study = plan->study.get();
  std::size_t a = 0;
  while (cfg.algorithms[a].label != "FSD-ACC") ++a;
  const AlgorithmEntry& e = cfg.algorithms[a];
  imubench::ParamSet point = e.grid_point(0);
  const double t0 = std::get<double>(point.at("threshold"));
  std::vector<std::size_t> all, tune, score;
  for (std::size_t i = 0; i < source.items(); ++i) (i < source.items() / 2 ? tune : score).push_back(i), all.push_back(i);
  const auto rp = study->refine_global(source, a, e, point, all, tune, score);
  ASSERT_TRUE(rp.has_value());
  ASSERT_EQ(rp->metrics.size(), score.size());
  const double t = std::get<double>(rp->params.at("threshold"));
  EXPECT_LE(std::abs(t - t0), 3.5);
  EXPECT_EQ(std::fmod(t - t0, 0.5), 0.0);
  const auto mean_acc = [&](const std::vector<std::size_t>& ids, double th) {
    imubench::ParamSet p = point;
    p["threshold"] = th;
    const auto det = imubench::make_detector(e.name, p);
    double sum = 0.0;
    for (std::size_t id : ids) {
      const auto item = source.load(id);
      const auto& s = item.sets.front();
      sum += imubench::accuracy(det->prepare(s)->sweep(s.truth->active, {th}).front());
    }
    return sum / static_cast<double>(ids.size());
  };
  EXPECT_GE(mean_acc(tune, t), mean_acc(tune, t0)) << "the search never loses on the tuning items";
  double scored = 0.0;
  for (const auto& m : rp->metrics) scored += m.front().value / static_cast<double>(score.size());
  EXPECT_EQ(rp->metrics.front().front().name, "accuracy");
  EXPECT_NEAR(scored, mean_acc(score, t), 1e-15);
}

}  // namespace

namespace {

// A [[sweep]] gives each source cell its own signals; the TAGP refinement's cached counts must be
// those of the cell's signals (keyed by algorithm and point only, the second cell failed: map::at).
TEST(DetectionStudy, SweptCellsRefineTheTagpOnTheirOwnSignals) {
  const fs::path dir = fs::temp_directory_path() / "imubench_detect_swept";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = imubench::engine::read_file(kConfig);
  text.replace(text.find("[metric]"), 8, "[[sweep]]\nkey = \"synth.daily_activity.snr_db\"\nvalues = [20.0, 6.0]\n\n[metric]");
  const fs::path cfg = dir / "detect_swept.toml";
  std::ofstream(cfg) << text;
  RunOptions o;
  o.out = (dir / "run").string();
  o.quiet = true;
  const fs::path run = run_experiment(cfg.string(), o);
  const CsvTable t = read_csv_file((run / "summary.csv").string());
  std::map<std::string, double> threshold;
  for (const auto& r : t.rows)
    if (r[t.column("stat")] == "tagp" && r[t.column("label")] == "FSD-ACC" && r[t.column("quantity")] == "param:threshold")
      threshold[r[t.column("cell_label")]] = std::stod(r[t.column("mean")]);
  ASSERT_EQ(threshold.size(), 2u);
  for (const auto& [cell, th] : threshold) EXPECT_EQ(std::fmod(th, 0.5), 0.0) << cell;
}

}  // namespace
