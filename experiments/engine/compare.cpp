#include "experiments/engine/compare.hpp"

#include <fmt/format.h>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/engine/csv.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/runner.hpp"
#include "experiments/engine/summary.hpp"
#include "experiments/engine/table_stats.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

struct RunRows {
  std::unique_ptr<const Plan> plan;
  Summary summary;
  std::map<std::size_t, std::string> signal_of;  ///< work item -> its cell label, recording and data seed
};

RunRows load_run(const std::string& dir) {
  RunRows r;
  r.plan = make_plan(config_of_run(dir), Workspace::current());
  r.summary = summarise(*r.plan, dir, false, false);
  const CsvTable trials = read_csv_file((fs::path(dir) / "trials.csv").string());
  const int item = trials.column("item"), cell = trials.column("cell_label"), rec = trials.column("recording"),
            seed = trials.column("data_seed");
  for (const auto& row : trials.rows)
    r.signal_of.emplace(
        std::stoul(row[static_cast<std::size_t>(item)]),
        row[static_cast<std::size_t>(cell)] + "\x1f" + row[static_cast<std::size_t>(rec)] + "\x1f" + row[static_cast<std::size_t>(seed)]);
  return r;
}

const std::map<std::size_t, double>* values_of(const RowSummary& r, const Plan& plan, const std::string& metric) {
  if (metric == plan.metric) return &r.optimum_by_item;
  const auto it = r.metric_by_item.find(metric);
  return it == r.metric_by_item.end() ? nullptr : &it->second;
}

double mean_over(const std::map<std::size_t, double>& v, const std::map<std::size_t, double>& other) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& [item, x] : v)
    if (const auto o = other.find(item); o != other.end() && std::isfinite(x) && std::isfinite(o->second)) {
      sum += x;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : NAN;
}

}  // namespace

Comparison compare_runs(const std::string& dir_a, const std::string& dir_b, const std::string& metric_in) {
  const RunRows a = load_run(dir_a), b = load_run(dir_b);
  Comparison c;
  c.run_a = dir_a;
  c.run_b = dir_b;
  c.id_a = manifest_id(dir_a);
  c.id_b = manifest_id(dir_b);
  c.metric = metric_in.empty() ? a.plan->metric : metric_in;
  if (metric_in.empty() && b.plan->metric != a.plan->metric)
    throw std::runtime_error(fmt::format("compare: the runs optimise different metrics ({}: {}, {}: {}); give --metric", dir_a,
                                         a.plan->metric, dir_b, b.plan->metric));
  c.larger_is_better = a.plan->study->maximize(c.metric);
  std::map<std::string, std::size_t> item_in_a;
  for (const auto& [item, signal] : a.signal_of) item_in_a.emplace(signal, item);
  std::map<std::size_t, std::size_t> b_to_a;
  for (const auto& [item, signal] : b.signal_of)
    if (const auto it = item_in_a.find(signal); it != item_in_a.end()) b_to_a.emplace(item, it->second);
  c.items_a = a.signal_of.size();
  c.items_b = b.signal_of.size();
  c.items_paired = b_to_a.size();
  if (b_to_a.empty()) throw std::runtime_error("compare: the runs share no work item (same cell, recording and data seed)");
  std::vector<stats::SignedRank> tests;
  bool metric_seen = false;
  for (const RowSummary& ra : a.summary.rows)
    for (const RowSummary& rb : b.summary.rows) {
      if (ra.cell_label != rb.cell_label || ra.label != rb.label) continue;
      const auto* va = values_of(ra, *a.plan, c.metric);
      const auto* vb_own = values_of(rb, *b.plan, c.metric);
      if (va == nullptr || vb_own == nullptr) continue;
      metric_seen = true;
      std::map<std::size_t, double> vb;  // B's values at A's item numbers
      for (const auto& [item, x] : *vb_own)
        if (const auto it = b_to_a.find(item); it != b_to_a.end()) vb.emplace(it->second, x);
      ComparedRow row{ra.cell_label, ra.label, mean_over(*va, vb), mean_over(vb, *va), {}, NAN};
      row.diff = paired_difference(vb, *va, statistics_seed(a.plan->cfg.master_seed, "compare\x1f" + ra.cell_label + "\x1f" + ra.label));
      tests.push_back(row.diff.test);
      c.rows.push_back(std::move(row));
    }
  if (!metric_seen) throw std::runtime_error(fmt::format("compare: no row present in both runs has metric '{}'", c.metric));
  const std::vector<double> adjusted = stats::holm(tests);
  for (std::size_t i = 0; i < c.rows.size(); ++i) c.rows[i].p_holm = adjusted[i];
  return c;
}

std::string comparison_markdown(const Comparison& c) {
  auto g = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("—"); };
  auto pv = [](double v) { return std::isfinite(v) ? fmt::format("{:.2g}", v) : std::string("—"); };
  std::string md = fmt::format(
      "# {} vs {}\n\nA = `{}` (run {}), B = `{}` (run {}). Metric `{}` ({} is better) at each work item's per-trial optimum, paired over "
      "the {} work items both runs have on the same signal (A {}, B {}). Δ = B − A with its 95 % BCa bootstrap interval; p: two-sided "
      "Wilcoxon signed-rank test, Holm-adjusted over the rows that differ on some trial (docs/statistics.md).\n\n",
      c.run_a, c.run_b, c.run_a, c.id_a, c.run_b, c.id_b, c.metric, c.larger_is_better ? "larger" : "smaller", c.items_paired, c.items_a,
      c.items_b);
  md += "| cell | row | n | A | B | Δ = B − A [95 % CI] | p | p (Holm) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : c.rows) {
    const std::string ci = std::isfinite(r.diff.ci.lo) ? fmt::format(" [{}, {}]", g(r.diff.ci.lo), g(r.diff.ci.hi)) : "";
    md += fmt::format("| {} | {} | {} | {} | {} | {}{} | {} | {} |\n", r.cell_label.empty() ? "—" : r.cell_label, r.label, r.diff.paired,
                      g(r.mean_a), g(r.mean_b), std::isfinite(r.diff.mean) ? fmt::format("{:+.4g}", r.diff.mean) : "—", ci,
                      pv(r.diff.test.p), pv(r.p_holm));
  }
  return md;
}

std::string comparison_json(const Comparison& c) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["run_a"] = {{"dir", c.run_a}, {"id", c.id_a}, {"work_items", c.items_a}};
  j["run_b"] = {{"dir", c.run_b}, {"id", c.id_b}, {"work_items", c.items_b}};
  j["metric"] = c.metric;
  j["larger_is_better"] = c.larger_is_better;
  j["paired_work_items"] = c.items_paired;
  j["rows"] = nlohmann::json::array();
  for (const auto& r : c.rows)
    j["rows"].push_back({{"cell", r.cell_label},
                         {"label", r.label},
                         {"n", r.diff.paired},
                         {"mean_a", num(r.mean_a)},
                         {"mean_b", num(r.mean_b)},
                         {"diff", num(r.diff.mean)},
                         {"diff_ci95", {num(r.diff.ci.lo), num(r.diff.ci.hi)}},
                         {"wilcoxon_p", num(r.diff.test.p)},
                         {"wilcoxon_exact", r.diff.test.exact},
                         {"p_holm", num(r.p_holm)}});
  return j.dump(2) + "\n";
}

}  // namespace imubench::engine
