// The INMED 2014 author's form against his own results (../shared/reference/inmed2014-author: his
// scripts run unchanged in Octave on the rig recordings): the "(author)" rows of
// experiments/configs/thesis/orient_real_inmed2014.toml, (1) evaluated at his per-recording optima —
// the filters are his to the printed digits — and (2) tuned by his search from his starts through
// the engine — the per-recording RMSE within 0.02 deg of his (issue 19); (3) the gating marker on
// the recordings read as his reader reads them is his.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <toml++/toml.h>

#include "algorithms/fusion/gated_marker.hpp"
#include "experiments/datasets/csv_reader.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/study_factory.hpp"
#include "support/test_support.hpp"

using namespace imubench;
namespace eng = imubench::engine;

namespace {

const std::string kConfig = std::string(IMUBENCH_SOURCE_DIR) + "/experiments/configs/thesis/orient_real_inmed2014.toml";

/// Our row label -> the reference's filter name.
const std::map<std::string, std::string>& author_rows() {
  static const std::map<std::string, std::string> m{{"QUEST (author)", "QUEST"},
                                                    {"KF (author)", "KF"},
                                                    {"KF (QUEST) (author)", "KF (QUEST)"},
                                                    {"G-KF (author)", "G-KF"},
                                                    {"G-KF (QUEST) (author)", "G-KF (QUEST)"}};
  return m;
}

struct Reference {
  double rmse_deg;
  std::vector<double> params;  // in the author's order, which is our rows' `tune` order
};

/// (recording, filter) -> the author's result.
std::map<std::pair<std::string, std::string>, Reference> reference() {
  const auto t = datasets::CsvTable::read(test::data_root() / "../reference/inmed2014-author/per_recording.csv");
  const auto rec = t.text("recording"), filter = t.text("filter"), params = t.text("params");
  const auto rmse = t.numeric("rmse_deg");
  std::map<std::pair<std::string, std::string>, Reference> out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Reference x{rmse[r], {}};
    std::stringstream ss(params[r]);
    for (std::string v; std::getline(ss, v, ';');) x.params.push_back(std::stod(v));
    out[{rec[r], filter[r]}] = x;
  }
  return out;
}

}  // namespace

TEST(Inmed2014Data, AuthorsFormAtHisOptimaGivesHisRmse) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig/pitch_fast_slow_01.csv");
  IMUBENCH_REQUIRE_DATA("../reference/inmed2014-author/per_recording.csv");
  const auto cfg = eng::load_config(kConfig);
  const auto study = eng::make_orientation_study(cfg);
  const auto ref = reference();
  const auto rig = datasets::make_dataset(cfg.dataset);
  double worst = 0.0;
  std::size_t n = 0;
  for (const auto& id : rig->recordings()) {
    eng::SourceItem it;
    it.id = id;
    it.sets.push_back(rig->load(id).series);
    for (std::size_t a = 0; a < cfg.algorithms.size(); ++a) {
      const auto& e = cfg.algorithms[a];
      const auto f = author_rows().find(e.label);
      if (f == author_rows().end()) continue;
      const Reference& r = ref.at({id, f->second});
      ASSERT_EQ(r.params.size(), e.tune.size()) << e.label;
      ParamSet ps = e.grid_point(0);
      for (std::size_t k = 0; k < e.tune.size(); ++k) ps[e.tune[k]] = r.params[k];
      for (const auto& s : e.start)  // the QUEST weights of the (QUEST) rows: his QUEST optimum
        if (!s.tuned) ps[s.name] = ref.at({id, "QUEST"}).params[s.row_param];
      const auto ev = study->evaluate(it, a, e, ps);
      ASSERT_FALSE(ev.status.is_failed()) << e.label << " on " << id << ": " << ev.status.str();
      const double d = ev.value(cfg.metric) - r.rmse_deg;
      worst = std::max(worst, std::abs(d));
      ++n;
      // his RMSE is printed to 6 decimals
      EXPECT_NEAR(ev.value(cfg.metric), r.rmse_deg, 1e-6) << e.label << " on " << id;
    }
  }
  EXPECT_EQ(n, 12u * author_rows().size());
  std::printf("at his optima: %zu (recording, row) pairs, max |ours - his| = %.2g deg\n", n, worst);
}

TEST(Inmed2014Data, AuthorsFormAndSearchReproduceHisRmseWithin002Deg) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig/pitch_fast_slow_01.csv");
  IMUBENCH_REQUIRE_DATA("../reference/inmed2014-author/per_recording.csv");
  // The config with its (author) rows only: his search from his starts, through the engine.
  toml::table cfg = toml::parse_file(kConfig);
  toml::array kept;
  for (const auto& n : *cfg["algorithm"].as_array()) {
    const auto label = n.as_table()->get("label")->value<std::string>();
    if (label && author_rows().count(*label)) kept.push_back(*n.as_table());
  }
  cfg.insert_or_assign("algorithm", kept);
  cfg.erase("table");
  const auto dir = std::filesystem::temp_directory_path() / "imubench_inmed2014_author";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "config.toml") << cfg;
  eng::RunOptions o;
  o.out = (dir / "run").string();
  o.threads = 2;
  o.quiet = true;
  eng::run_experiment((dir / "config.toml").string(), o);

  const auto ref = reference();
  const auto t = datasets::CsvTable::read(dir / "run" / "trials.csv");
  const auto label = t.text("label"), stage = t.text("stage"), rec = t.text("recording"), status = t.text("status");
  const auto value = t.numeric("value");
  std::map<std::string, double> worst;
  std::size_t n = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (stage[r] != "tuned") continue;
    const std::string& filter = author_rows().at(label[r]);
    const double d = value[r] - ref.at({rec[r], filter}).rmse_deg;
    worst[label[r]] = std::max(worst[label[r]], std::abs(d));
    ++n;
    EXPECT_EQ(status[r], "ok") << label[r] << " on " << rec[r];
    EXPECT_NEAR(value[r], ref.at({rec[r], filter}).rmse_deg, 0.02) << label[r] << " on " << rec[r];
  }
  EXPECT_EQ(n, 12u * author_rows().size());
  for (const auto& [l, w] : worst) std::printf("%-22s max |ours - his| over 12 recordings = %.2g deg\n", l.c_str(), w);
  std::filesystem::remove_all(dir);
}

// The fraction of samples his FSD marker calls intense (the reference README, 3 decimals), and
// ours: the same on every recording read without the first data row; with it, the frames shift by
// one sample and 06, 07 and 10 come out differently.
TEST(Inmed2014Data, FsdMarkerIsHisOnTheRecordingsReadAsHisReaderReadsThem) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig/pitch_fast_slow_01.csv");
  const double his[12] = {0.305, 0.317, 0.338, 0.272, 0.270, 0.421, 0.372, 0.394, 0.336, 0.618, 0.259, 0.358};
  const GatedMarker marker{MarkerParams{}, detector_factory()};  // fsd, 6 dB, the authors' frame alignment
  const auto fraction = [&](const ImuSeries& s) {
    const auto m = marker.compute(s);
    return static_cast<double>(std::count(m->begin(), m->end(), 1)) / static_cast<double>(m->size());
  };
  const auto author = datasets::make_dataset("wagyromag_rig_inmed2014"), all = datasets::make_dataset("wagyromag_rig");
  const auto ids = author->recordings();
  ASSERT_EQ(ids.size(), 12u);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const double ours = fraction(author->load(ids[i]).series), kept = fraction(all->load(ids[i]).series);
    std::printf("%s: intense %.3f (his %.3f), with the first row kept %.3f\n", ids[i].c_str(), ours, his[i], kept);
    EXPECT_NEAR(ours, his[i], 0.0005) << ids[i];
    if (std::abs(kept - his[i]) > 0.05) ++differ;
  }
  EXPECT_EQ(differ, 3u);  // 06, 07, 10
}
