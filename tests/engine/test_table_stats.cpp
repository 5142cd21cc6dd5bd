// The tables' uncertainty (table_stats.hpp, statistics.hpp): the intervals, the paired comparison
// with the best row and its mark, Holm, the rank blocks and the Kendall τ sidecar; the same bytes
// for any thread count; `run --with` equal to running the config with the row from scratch; and
// `compare`. The numbers themselves are checked against scipy in tests/stats.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/engine/added_row.hpp"
#include "experiments/engine/compare.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/statistics.hpp"
#include "experiments/engine/table_stats.hpp"
#include "experiments/engine/table_writers.hpp"

using namespace imubench::engine;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(study = "orientation"
trials = 8
master_seed = 11
[source]
kind = "synth"
scenario = "limb_pitch"
[[algorithm]]
name = "kf"
label = "A"
[[algorithm]]
name = "kf"
label = "B"
[[algorithm]]
name = "kf"
label = "C"
[[table]]
stem = "t"
)";

RowSummary row(const std::string& label, const std::vector<double>& v, std::size_t cell = 0) {
  RowSummary r;
  r.label = label;
  r.key = r.reference_key = {label};
  r.cell = cell;
  r.cell_label = cell ? "c1" : "";
  r.n_trials = v.size();
  Stat s;
  s.n = v.size();
  s.mean = 0;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  s.sd = 0;
  r.optimum.push_back({"rmse_deg", s});
  for (std::size_t i = 0; i < v.size(); ++i) r.optimum_by_item[i + 100 * cell] = v[i];
  return r;
}

TableInputs inputs(const ExperimentConfig& cfg, const fs::path& reference) {
  TableInputs in;
  in.cfg = &cfg;
  in.metric = "rmse_deg";
  in.trials = cfg.trials;
  in.run_id = "test";
  in.reference_dir = reference;
  return in;
}

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("imubench_tstats_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string cell(const CsvTable& t, std::size_t r, const std::string& col) {
  const int c = t.column(col);
  EXPECT_GE(c, 0) << col;
  return c < 0 ? "" : t.rows[r][static_cast<std::size_t>(c)];
}

// A is best; B is A plus noise around zero (not distinguishable); C is worse on every trial, by
// 1 + 0.01 i (distinct differences: the exact test applies).
const std::vector<double> kA{1.0, 1.2, 0.9, 1.1, 1.3, 1.0, 0.8, 1.2};
const std::vector<double> kB{1.05, 1.15, 0.95, 1.12, 1.25, 1.02, 0.83, 1.18};
std::vector<double> worse_than_a() {
  std::vector<double> c;
  for (std::size_t i = 0; i < kA.size(); ++i) c.push_back(kA[i] + 1.0 + 0.01 * static_cast<double>(i));
  return c;
}
const std::vector<double> kC = worse_than_a();

}  // namespace

TEST(Statistics, HolmMatchesItsDefinitionAndKeepsNaN) {
  // p sorted: 0.01 (x3), 0.02 (x2 -> 0.04, max with 0.03), 0.04 (x1); NaN does not count.
  const auto h = stats::holm({0.04, NAN, 0.01, 0.02});
  EXPECT_DOUBLE_EQ(h[2], 0.03);
  EXPECT_DOUBLE_EQ(h[3], 0.04);
  EXPECT_DOUBLE_EQ(h[0], 0.04);
  EXPECT_TRUE(std::isnan(h[1]));
}

TEST(Statistics, HolmLeavesRowsEqualOnEveryTrialOutOfTheFamily) {
  // Two real tests and three rows equal to their reference on every trial (a `compare` of a
  // `run --with` against its base): the equal rows get 1 and do not multiply the others' p.
  const auto differs = stats::wilcoxon_signed_rank({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});  // exact 2/64
  const auto equal = stats::wilcoxon_signed_rank({0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  ASSERT_EQ(equal.n, 0u);
  ASSERT_DOUBLE_EQ(equal.p, 1.0);
  const auto h = stats::holm(std::vector<stats::SignedRank>{equal, differs, equal, differs, equal, stats::SignedRank{}});
  EXPECT_DOUBLE_EQ(h[1], 2.0 * differs.p);  // a family of two, not five
  EXPECT_DOUBLE_EQ(h[3], 2.0 * differs.p);
  EXPECT_EQ(h[0], 1.0);
  EXPECT_EQ(h[4], 1.0);
  EXPECT_TRUE(std::isnan(h[5]));  // no paired value: no test
}

TEST(Statistics, ExactWilcoxonOfFivePositiveDifferencesIsOneSixteenth) {
  const auto r = stats::wilcoxon_signed_rank({0.1, 0.2, 0.3, 0.4, 0.5});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p, 2.0 / 32.0);  // the smallest two-sided p of n = 5: no table row can be distinguished below 6 trials
  EXPECT_DOUBLE_EQ(r.statistic, 0.0);
}

TEST(Statistics, BootstrapIntervalHoldsTheMeanAndIsDegenerateForConstantData) {
  const auto ci = stats::bootstrap_mean_ci(kC, 5);
  double mean = 0;
  for (double x : kC) mean += x / 8.0;
  EXPECT_LT(ci.lo, mean);
  EXPECT_GT(ci.hi, mean);
  const auto flat = stats::bootstrap_mean_ci({2.5, 2.5, 2.5}, 5);
  EXPECT_EQ(flat.lo, 2.5);
  EXPECT_EQ(flat.hi, 2.5);
  EXPECT_TRUE(std::isnan(stats::bootstrap_mean_ci({1.0}, 5).lo));
}

TEST(Statistics, KendallOfTheSameAndTheReversedOrderIsPlusAndMinusOne) {
  EXPECT_DOUBLE_EQ(stats::kendall_tau_b({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(stats::kendall_tau_b({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
}

TEST(TableStats, RowsCarryIntervalsThePairedTestAndTheMarkInCsvMdAndTex) {
  const fs::path dir = fresh("marks");
  const fs::path ref = dir / "reference";
  fs::create_directories(ref);
  write_file_atomic(ref / "t.csv", "algorithm,rmse_mean,rmse_sd\nA,1.0,0.1\nB,3.0,0.1\nC,2.0,0.1\n");
  const ExperimentConfig cfg = parse_config(std::string(kConfig) + "reference = \"t\"\n", "t.toml");
  const std::vector<RowSummary> rows{row("A", kA), row("B", kB), row("C", kC)};
  write_tables(dir, build_tables(inputs(cfg, ref), rows));
  const CsvTable t = read_csv_file((dir / "tables" / "t.csv").string());
  EXPECT_EQ(cell(t, 0, "vs_best"), "best");
  EXPECT_EQ(cell(t, 1, "vs_best"), "tied");
  EXPECT_EQ(cell(t, 2, "vs_best"), "distinct");
  EXPECT_EQ(cell(t, 2, "best_row"), "A");
  EXPECT_EQ(cell(t, 0, "wilcoxon_p"), "");
  // C − A > 0 on all 8 trials: exact p = 2 / 2^8; Holm over B and C doubles it at most.
  EXPECT_DOUBLE_EQ(std::stod(cell(t, 2, "wilcoxon_p")), 2.0 / 256.0);
  EXPECT_DOUBLE_EQ(std::stod(cell(t, 2, "wilcoxon_p_holm")), 4.0 / 256.0);
  EXPECT_NEAR(std::stod(cell(t, 2, "diff_vs_best_mean")), 1.035, 1e-12);
  EXPECT_LT(std::stod(cell(t, 2, "diff_vs_best_ci95_lo")), 1.035);
  EXPECT_GT(std::stod(cell(t, 2, "diff_vs_best_ci95_lo")), 1.0);  // every difference is 1 .. 1.07
  EXPECT_LT(std::stod(cell(t, 2, "diff_vs_best_ci95_hi")), 1.07);
  EXPECT_LT(std::stod(cell(t, 0, "ci95_lo")), 1.0625);
  EXPECT_GT(std::stod(cell(t, 0, "ci95_hi")), 1.0625);
  EXPECT_NEAR(std::stod(cell(t, 0, "median")), 1.05, 1e-15);  // (1.0 + 1.1) / 2
  EXPECT_NEAR(std::stod(cell(t, 0, "q1")), 0.975, 1e-15);     // type 7: 0.9 + 0.75 (1.0 - 0.9)
  const std::string md = read_file(dir / "tables" / "t.md");
  EXPECT_NE(md.find("tied (≈ A)"), std::string::npos) << md;
  EXPECT_NE(md.find("Friedman χ²(2)"), std::string::npos) << md;
  EXPECT_NE(md.find("Kendall τ-b = 0.333"), std::string::npos) << md;  // ours A < B < C, thesis A < C < B
  const std::string tex = read_file(dir / "tables" / "t.tex");
  EXPECT_NE(tex.find("distinct"), std::string::npos) << tex;
  EXPECT_NE(tex.find(" & 1.05 [0.975, "), std::string::npos) << tex;  // A's median [IQR]
  EXPECT_NE(tex.find(" & +1.035 ["), std::string::npos) << tex;       // C's Δ vs best with its interval
  EXPECT_NE(tex.find("$\\Delta$ vs best"), std::string::npos) << tex;
  const CsvTable ranks = read_csv_file((dir / "tables" / "t_ranks.csv").string());
  ASSERT_EQ(ranks.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(std::stod(cell(ranks, 0, "average_rank")), 1.375);  // B beats A on 3 of 8 trials: (5·1 + 3·2) / 8
  EXPECT_DOUBLE_EQ(std::stod(cell(ranks, 2, "average_rank")), 3.0);
  const CsvTable tau = read_csv_file((dir / "tables" / "t_kendall.csv").string());
  EXPECT_NEAR(std::stod(cell(tau, 0, "kendall_tau_b")), 1.0 / 3.0, 1e-15);
  const std::string pub = read_file(dir / "tables" / "publish.csv");
  EXPECT_NE(pub.find("t_ranks.csv,beyond"), std::string::npos);
  EXPECT_NE(pub.find("t_kendall.csv,beyond"), std::string::npos);
}

TEST(TableStats, EqualRowsGetEqualIntervalsAndTheSeedComesFromTheMasterSeed) {
  const ExperimentConfig cfg = parse_config(kConfig, "t.toml");
  const std::vector<RowSummary> rows{row("A", kA), row("B", kC), row("C", kC)};
  const auto t1 = build_tables(inputs(cfg, fs::path(IMUBENCH_SOURCE_DIR) / "reference" / "thesis"), rows);
  EXPECT_EQ(t1[0].rows[1].uncertainty.ci.lo, t1[0].rows[2].uncertainty.ci.lo);
  EXPECT_EQ(t1[0].rows[1].uncertainty.vs_best.ci.hi, t1[0].rows[2].uncertainty.vs_best.ci.hi);
  EXPECT_EQ(table_csv(t1[0]), table_csv(build_tables(inputs(cfg, fs::path()), rows)[0]));
  ExperimentConfig other = cfg;
  other.master_seed = 12;
  EXPECT_NE(build_tables(inputs(other, fs::path()), rows)[0].rows[1].uncertainty.ci.lo, t1[0].rows[1].uncertainty.ci.lo);
}

TEST(TableStats, FewerThanFiveCommonTrialsOrThreeRowsGiveNoRanks) {
  const ExperimentConfig cfg = parse_config(kConfig, "t.toml");
  const std::vector<double> four{1, 2, 3, 4};
  auto t = build_tables(inputs(cfg, fs::path()), {row("A", four), row("B", four), row("C", four)});
  EXPECT_TRUE(t[0].ranks.empty());
  t = build_tables(inputs(cfg, fs::path()), {row("A", kA), row("B", kB)});
  EXPECT_TRUE(t[0].ranks.empty());
}

TEST(TableStats, MultiCellTablesPairEachRowWithTheBestOfItsCell) {
  std::string text = kConfig;
  text = text.substr(0, text.find("[[table]]")) +
         "[[sweep]]\nkey = \"synth.limb_pitch.intensity\"\nvalues = [\"low\", \"high\"]\n[[table]]\nstem = \"t\"\n";
  const ExperimentConfig cfg = parse_config(text, "t.toml");
  // cell 0: A best; cell 1: C best (C's values there are the smallest)
  const std::vector<RowSummary> rows{row("A", kA), row("C", kC), row("A", kC, 1), row("C", kA, 1)};
  const auto t = build_tables(inputs(cfg, fs::path()), rows);
  ASSERT_TRUE(t[0].multi_cell);
  EXPECT_EQ(t[0].rows[0].uncertainty.mark, "best");
  EXPECT_EQ(t[0].rows[1].uncertainty.best->label, "A");
  EXPECT_EQ(t[0].rows[3].uncertainty.mark, "best");
  EXPECT_EQ(t[0].rows[2].uncertainty.best->label, "C");
  EXPECT_EQ(t[0].rows[2].uncertainty.best->cell, 1u);
}

TEST(AddedRow, TheRowJoinsEveryTableThatListsItsRowsAndFlagErrorsNameTheFlag) {
  std::string text = kConfig;
  text += "[[table]]\nstem = \"only_a\"\nrows = [\"A\"]\n";
  AddedRow r;
  r.name = "madgwick";
  r.label = "mine";
  r.grid = {"beta=logspace:-2:0:3"};
  r.tuner = "nelder_mead";
  r.tune = {"beta=0.001:1"};
  const std::string with = config_with_row(text, r, "a base run");
  const ExperimentConfig cfg = parse_config(with, "t.toml");
  ASSERT_EQ(cfg.algorithms.size(), 4u);
  EXPECT_TRUE(cfg.algorithms.back().in_every_table);
  EXPECT_EQ(cfg.algorithms.back().grid_size(), 3u);
  EXPECT_EQ(cfg.algorithms.back().tuner, "nelder_mead");
  EXPECT_EQ(cfg.tables[1].rows, (std::vector<std::string>{"A", "mine"}));
  EXPECT_TRUE(cfg.tables[0].rows.empty());  // every row already
  r.grid = {"beta"};
  EXPECT_THROW(config_with_row(text, r, ""), std::invalid_argument);
  r.grid = {"beta=linspace:1:2"};
  EXPECT_THROW(config_with_row(text, r, ""), std::invalid_argument);
}

TEST(AddedRow, RunWithEqualsTheConfigWithTheRowRunFromScratchAndCompareSeesNoChange) {
  const std::string config = std::string(IMUBENCH_SOURCE_DIR) + "/tests/configs/determinism.toml";
  RunOptions o;
  o.quiet = true;
  o.quick = true;
  o.threads = 2;
  o.out = fresh("base").string();
  run_experiment(config, o);
  AddedRow r;
  r.name = "kf_dynamic";
  r.label = "G-KF";
  r.base = o.out;
  RunOptions w = o;
  w.out = fresh("with").string();
  run_with_row(config, r, w);
  // The same config with the row, every row run: the same trials.csv bytes.
  const fs::path full = fresh("full");
  write_file_atomic(full / "with.toml", config_with_row(read_file(config), r, fmt::format("{} (run {})", display_path(o.out), "x")));
  RunOptions f = o;
  f.out = (full / "run").string();
  f.threads = 1;
  run_experiment((full / "with.toml").string(), f);
  EXPECT_EQ(read_file(fs::path(w.out) / "trials.csv"), read_file(full / "run" / "trials.csv"));
  // Two threads and one, reused and run: the same table bytes (intervals included).
  EXPECT_EQ(read_file(fs::path(w.out) / "tables" / "smoke.csv"), read_file(full / "run" / "tables" / "smoke.csv"));
  const std::string md = read_file(fs::path(w.out) / "tables" / "smoke.md");
  EXPECT_NE(md.find("| G-KF |"), std::string::npos) << md;
  EXPECT_NE(md.find("added by `imubench run --with`"), std::string::npos);
  // Only the new row ran: the base rows took no thread time.
  const auto m = nlohmann::json::parse(read_file(fs::path(w.out) / "manifest.json")).at("algorithm_thread_time_s");
  EXPECT_EQ(m.at("KF").get<double>(), 0.0);
  EXPECT_EQ(m.at("KF (anms)").get<double>(), 0.0);
  EXPECT_GT(m.at("G-KF").get<double>(), 0.0);
  const Comparison c = compare_runs(o.out, w.out, "");
  EXPECT_EQ(c.items_paired, c.items_a);
  ASSERT_EQ(c.rows.size(), 4u);  // KF and KF (anms), two cells; G-KF is in B only
  for (const auto& row : c.rows) {
    EXPECT_EQ(row.diff.mean, 0.0);
    EXPECT_EQ(row.diff.test.p, 1.0);
  }
  EXPECT_NE(comparison_json(c).find("\"paired_work_items\""), std::string::npos);
  // A base run of another text is refused.
  AddedRow bad = r;
  bad.base = full / "run";
  EXPECT_THROW(run_with_row(config, bad, w), std::invalid_argument);
}
