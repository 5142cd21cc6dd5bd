// Tables: the improvement columns of a [[table]] with `improvement` pairs (INMED 2014's gating gain),
// computed per trial from the two rows' optima and paired by work item.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/table_model.hpp"
#include "experiments/engine/table_writers.hpp"

using namespace imubench::engine;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(study = "orientation"
trials = 3
[source]
kind = "synth"
scenario = "limb_pitch"
[[algorithm]]
name = "kf"
label = "KF"
[[algorithm]]
name = "kf_dynamic"
label = "G-KF"
[[table]]
stem = "gated"
rows = ["KF", "G-KF"]
improvement = [["G-KF", "KF"]]
)";

RowSummary row(const std::string& label, std::map<std::size_t, double> by_item) {
  RowSummary r;
  r.label = label;
  r.key = {label};
  r.reference_key = {label};
  r.n_trials = by_item.size();
  std::vector<double> v;
  for (const auto& [i, x] : by_item) v.push_back(x);
  Stat s;
  s.n = v.size();
  s.mean = 0;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  s.sd = 0;
  r.optimum.push_back({"rmse_deg", s});
  r.optimum_by_item = std::move(by_item);
  return r;
}

/// The tables of a config's rows as a run writes them (a detection table: larger is better).
void render_tables(const fs::path& dir, const ExperimentConfig& cfg, const std::vector<RowSummary>& rows,
                   const std::map<std::string, std::vector<RowSummary>>& subsets = {}) {
  TableInputs in;
  in.cfg = &cfg;
  in.larger_is_better = cfg.study == "detection";
  in.metric = in.larger_is_better ? "accuracy" : "rmse_deg";
  in.trials = cfg.trials;
  in.run_id = "test";
  in.reference_dir = fs::path(IMUBENCH_SOURCE_DIR) / "reference" / "thesis";
  write_tables(dir, build_tables(in, rows, subsets));
}

std::string cell(const CsvTable& t, std::size_t r, const std::string& col) {
  const int c = t.column(col);
  EXPECT_GE(c, 0) << col;
  return c < 0 ? "" : t.rows[r][static_cast<std::size_t>(c)];
}

}  // namespace

TEST(Tables, ImprovementIsTheMeanOfPairedPerTrialGainsTo1e12) {
  ExperimentConfig cfg = parse_config(kConfig, "gated.toml");
  // Items paired by index; item 3 of G-KF has no KF partner and must be ignored.
  const std::vector<RowSummary> rows{row("KF", {{0, 4.0}, {1, 2.0}, {2, 5.0}}), row("G-KF", {{0, 3.0}, {1, 2.5}, {2, 4.0}, {3, 1.0}})};
  const fs::path dir = fs::temp_directory_path() / "imubench_test_tables";
  fs::remove_all(dir);
  render_tables(dir, cfg, rows);
  const CsvTable t = read_csv_file((dir / "tables" / "gated.csv").string());
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(cell(t, 0, "improvement_vs"), "");
  EXPECT_EQ(cell(t, 1, "improvement_vs"), "KF");
  // gains 25 %, -25 %, 20 %
  const double mean = (25.0 - 25.0 + 20.0) / 3.0;
  const double sd = std::sqrt((std::pow(25.0 - mean, 2) + std::pow(-25.0 - mean, 2) + std::pow(20.0 - mean, 2)) / 2.0);
  EXPECT_NEAR(std::stod(cell(t, 1, "improvement_pct_mean")), mean, 1e-12);
  EXPECT_NEAR(std::stod(cell(t, 1, "improvement_pct_sd")), sd, 1e-12);
  EXPECT_EQ(cell(t, 1, "n_worse"), "1");
  const std::string md = read_file(dir / "tables" / "gated.md");
  EXPECT_NE(md.find("Gating gain as the paper prints it"), std::string::npos) << md;
  EXPECT_NE(md.find("| trials worse | 1/3 |"), std::string::npos) << md;
  fs::remove_all(dir);
}

TEST(Tables, ImprovementWithAnUnknownLabelNamesTheKey) {
  std::string text = kConfig;
  text.replace(text.find("[[\"G-KF\", \"KF\"]]"), 16, "[[\"G-KF\", \"XX\"]]");
  try {
    parse_config(text, "gated.toml");
    FAIL() << "accepted an unknown baseline";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("table[0].improvement"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'XX'"), std::string::npos) << e.what();
  }
}

// A thesis detection table keeps one row per proposal, the variant the thesis printed
// (our numbers for it, beside the thesis's), and names our best variant; the extended table keeps
// every row.
TEST(Tables, BestVariantTablesShowTheThesisVariantAndNameOursFirstAppearanceOrder) {
  const char* text = R"(study = "detection"
trials = 2
[source]
kind = "synth"
scenario = "daily_activity"
[[algorithm]]
name = "fsd"
label = "FSD-ACC"
key = ["FSD", "ACC"]
[[algorithm]]
name = "shod"
label = "SHOD"
key = ["SHOD", ""]
[[algorithm]]
name = "fsd"
label = "FSD-PROD"
key = ["FSD", "PROD"]
[[algorithm]]
name = "frd"
label = "FRD-ACC"
key = ["FRD", "ACC"]
[[table]]
stem = "best"
reference = "detect_synthetic"
best_variant = true
[[table]]
stem = "all"
)";
  ExperimentConfig cfg = parse_config(text, "best.toml");
  auto mk = [](const std::string& label, std::vector<std::string> key, double acc) {
    RowSummary r = row(label, {{0, acc}, {1, acc}});
    r.key = key;
    r.reference_key = key;
    r.optimum.front().first = "accuracy";
    // The optimum's threshold is a metric and a varied parameter of the same name.
    Stat th;
    th.n = 2;
    th.mean = 0.5;
    r.optimum.push_back({"threshold", th});
    r.optimum.push_back({"param:threshold", th});
    return r;
  };
  const std::vector<RowSummary> rows{mk("FSD-ACC", {"FSD", "ACC"}, 0.99), mk("SHOD", {"SHOD", ""}, 0.95),
                                     mk("FSD-PROD", {"FSD", "PROD"}, 0.9), mk("FRD-ACC", {"FRD", "ACC"}, 0.8)};
  const fs::path dir = fs::temp_directory_path() / "imubench_test_tables_best";
  fs::remove_all(dir);
  render_tables(dir, cfg, rows);
  const CsvTable best = read_csv_file((dir / "tables" / "best.csv").string());
  ASSERT_EQ(best.rows.size(), 3u);
  // FSD at its first place, as the variant the thesis printed (PROD, 0.9470 in the reference) ...
  EXPECT_EQ(cell(best, 0, "detector"), "FSD");
  EXPECT_EQ(cell(best, 0, "variant"), "PROD");
  EXPECT_EQ(cell(best, 0, "ours_mean"), "0.9");
  EXPECT_EQ(cell(best, 0, "thesis_mean"), "0.9470");
  // ... naming our best variant
  EXPECT_EQ(cell(best, 0, "best_variant"), "ACC");
  EXPECT_EQ(cell(best, 0, "best_variant_mean"), "0.99");
  // SHOD's printed variant is its best: "same", its numbers not repeated.
  EXPECT_EQ(cell(best, 1, "detector"), "SHOD");
  EXPECT_EQ(cell(best, 1, "best_variant"), "same");
  EXPECT_EQ(cell(best, 1, "best_variant_mean"), "");
  // Every column name once: the parameter is param_threshold_*.
  std::set<std::string> names(best.header.begin(), best.header.end());
  EXPECT_EQ(names.size(), best.header.size());
  EXPECT_EQ(cell(best, 1, "threshold_mean"), "0.5");
  EXPECT_EQ(cell(best, 1, "param_threshold_mean"), "0.5");
  // A proposal the thesis did not print keeps its first row (FRD: acc), no thesis number.
  EXPECT_EQ(cell(best, 2, "detector"), "FRD");
  EXPECT_EQ(cell(best, 2, "thesis_mean"), "");
  EXPECT_EQ(read_csv_file((dir / "tables" / "all.csv").string()).rows.size(), 4u);
  EXPECT_THROW(parse_config(std::string(text) + "best_variant = 1\n", "bad.toml"), ConfigError);
}

// A [[table]] `metric` shows another quantity of the same per-trial optimum as ours (the
// config's metric stays a column, its TAGP and held out are not shown beside it, nor the thesis's
// numbers of that metric), and a table that names `recordings` is rendered from its own rows.
TEST(Tables, AnotherMetricAsOursAndASubsetTableRenderTheirOwnNumbers) {
  const char* text = R"(study = "detection"
[source]
kind = "dataset"
dataset = "broad"
recordings = ["r1", "r2", "r3"]
[[algorithm]]
name = "shod"
label = "SHOD"
key = ["SHOD", ""]
[[table]]
stem = "agree"
reference = "detect_real"
metric = "agreement"
[[table]]
stem = "pair"
recordings = ["r1", "r2"]
)";
  ExperimentConfig cfg = parse_config(text, "agree.toml");
  cfg.metric = "accuracy";
  auto mk = [](double acc, double agree) {
    RowSummary r = row("SHOD", {{0, acc}, {1, acc}});
    r.key = r.reference_key = {"SHOD", ""};
    r.optimum.front().first = "accuracy";
    Stat a;
    a.mean = agree;
    a.sd = 0.0;
    a.n = 2;
    r.optimum.push_back({"agreement", a});
    r.tagp.push_back({"accuracy", r.optimum.front().second});
    return r;
  };
  const std::vector<RowSummary> all{mk(0.9, 0.8)};
  const std::map<std::string, std::vector<RowSummary>> subsets{{"pair", {mk(0.7, 0.6)}}};
  const fs::path dir = fs::temp_directory_path() / "imubench_test_tables_agree";
  fs::remove_all(dir);
  render_tables(dir, cfg, all, subsets);
  const CsvTable agree = read_csv_file((dir / "tables" / "agree.csv").string());
  ASSERT_EQ(agree.rows.size(), 1u);
  EXPECT_EQ(cell(agree, 0, "ours_mean"), "0.8");
  EXPECT_EQ(cell(agree, 0, "accuracy_mean"), "0.9");
  EXPECT_EQ(cell(agree, 0, "tagp_mean"), "");
  EXPECT_EQ(cell(agree, 0, "thesis_mean"), "");
  const std::string md = read_file(dir / "tables" / "agree.md");
  EXPECT_NE(md.find("Metric: `agreement`, mean ± sd over trials at each trial's `accuracy` optimum"), std::string::npos) << md;
  EXPECT_EQ(md.find("| thesis |"), std::string::npos) << md;
  const CsvTable pair = read_csv_file((dir / "tables" / "pair.csv").string());
  ASSERT_EQ(pair.rows.size(), 1u);
  EXPECT_EQ(cell(pair, 0, "ours_mean"), "0.7");
  EXPECT_EQ(cell(pair, 0, "tagp_mean"), "0.7");
  EXPECT_NE(read_file(dir / "tables" / "pair.md").find("This table: the run's recordings r1, r2"), std::string::npos);
}

TEST(Tables, TableRecordingsOutsideTheSourceNameTheKey) {
  auto msg = [](const std::string& extra) {
    try {
      parse_config("study = \"detection\"\n[source]\nkind = \"" + extra +
                       "\n[[algorithm]]\nname = \"shod\"\n[[table]]\nstem = \"t\"\n"
                       "recordings = [\"r9\"]\n",
                   "t.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("dataset\"\ndataset = \"broad\"\nrecordings = [\"r1\"]").find("table[0].recordings: 'r9' is not among source.recordings"),
            std::string::npos);
  EXPECT_NE(msg("synth\"\nscenario = \"daily_activity\"").find("table[0].recordings: needs a dataset source"), std::string::npos);
}
