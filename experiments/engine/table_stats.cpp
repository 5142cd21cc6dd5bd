#include "experiments/engine/table_stats.hpp"

#include <algorithm>
#include <set>

#include "experiments/engine/files.hpp"
#include "experiments/engine/seeds.hpp"

namespace imubench::engine {

namespace {

std::vector<double> finite_values(const std::map<std::size_t, double>& by_item) {
  std::vector<double> v;
  for (const auto& [item, x] : by_item)
    if (std::isfinite(x)) v.push_back(x);
  return v;
}

/// Rows of the table by block: one per source cell shown, in table order.
std::vector<std::vector<std::size_t>> blocks_of(const TableModel& t) {
  std::vector<std::vector<std::size_t>> blocks;
  std::map<std::size_t, std::size_t> slot;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::size_t cell = t.multi_cell ? t.rows[i].summary->cell : 0;
    const auto [it, fresh] = slot.emplace(cell, blocks.size());
    if (fresh) blocks.emplace_back();
    blocks[it->second].push_back(i);
  }
  return blocks;
}

/// The name a block's bootstraps are seeded with: rows with the same values get the same interval.
std::string block_name(const TableModel& t, const TableRow& row) { return t.spec.stem + "\x1f" + row.summary->cell_label; }

/// Each row of a block against the block's best row (by mean; ties: the first), Holm over the others.
void paired_with_best(TableModel& t, const std::vector<std::size_t>& block) {
  std::optional<std::size_t> best;
  for (std::size_t i : block) {
    const double m = t.rows[i].head.mean;
    if (!std::isfinite(m)) continue;
    if (!best || (t.larger_is_better ? m > t.rows[*best].head.mean : m < t.rows[*best].head.mean)) best = i;
  }
  if (!best) return;
  const auto& best_values = headline_by_item(*t.rows[*best].summary, t);
  std::vector<stats::SignedRank> tests;
  for (std::size_t i : block) {
    RowUncertainty& u = t.rows[i].uncertainty;
    u.best = t.rows[*best].summary;
    if (i == *best) {
      tests.emplace_back();
      continue;
    }
    u.vs_best = paired_difference(headline_by_item(*t.rows[i].summary, t), best_values,
                                  statistics_seed(t.master_seed, block_name(t, t.rows[i]) + "\x1f" + "vs_best"));
    tests.push_back(u.vs_best.test);
  }
  const std::vector<double> adjusted = stats::holm(tests);
  for (std::size_t k = 0; k < block.size(); ++k) {
    RowUncertainty& u = t.rows[block[k]].uncertainty;
    u.p_holm = adjusted[k];
    if (block[k] == *best)
      u.mark = "best";
    else if (std::isfinite(u.p_holm))
      u.mark = u.p_holm >= kStatsAlpha ? "tied" : "distinct";
  }
}

/// Friedman and Nemenyi over the trials every row of the block with a value has (rows failed on
/// every trial are left out).
void rank_block(TableModel& t, const std::vector<std::size_t>& block) {
  RankBlock rb;
  rb.cell_label = t.rows[block.front()].summary->cell_label;
  std::optional<std::set<std::size_t>> common;
  for (std::size_t i : block) {
    const auto& by_item = headline_by_item(*t.rows[i].summary, t);
    std::set<std::size_t> items;
    for (const auto& [item, x] : by_item)
      if (std::isfinite(x)) items.insert(item);
    if (items.empty()) continue;
    rb.rows.push_back(i);
    if (!common) {
      common = std::move(items);
      continue;
    }
    std::set<std::size_t> both;
    std::set_intersection(common->begin(), common->end(), items.begin(), items.end(), std::inserter(both, both.end()));
    common = std::move(both);
  }
  if (rb.rows.size() < kRankMinRows || !common || common->size() < kRankMinTrials) return;
  std::vector<std::vector<double>> values;
  for (std::size_t item : *common) {
    std::vector<double> v;
    for (std::size_t i : rb.rows) v.push_back(headline_by_item(*t.rows[i].summary, t).at(item));
    values.push_back(std::move(v));
  }
  rb.friedman = stats::friedman_nemenyi(values, t.larger_is_better, kStatsAlpha);
  t.ranks.push_back(std::move(rb));
}

void agreement_with_thesis(TableModel& t) {
  if (!t.has_reference) return;
  std::vector<double> ours, thesis;
  for (const auto& row : t.rows) {
    if (row.thesis.mean.empty() || !std::isfinite(row.head.mean)) continue;
    try {
      thesis.push_back(std::stod(row.thesis.mean));
    } catch (const std::exception&) {
      continue;  // a reference cell that is not a number ("—")
    }
    ours.push_back(row.head.mean);
  }
  if (ours.size() < 2) return;
  t.vs_thesis = RankAgreement{ours.size(), stats::kendall_tau_b(ours, thesis)};
}

}  // namespace

std::uint64_t statistics_seed(std::uint64_t master_seed, const std::string& name) {
  return derive(master_seed, std::stoull(hash_hex(name), nullptr, 16));
}

PairedDifference paired_difference(const std::map<std::size_t, double>& row, const std::map<std::size_t, double>& reference,
                                   std::uint64_t seed) {
  PairedDifference out;
  std::vector<double> d;
  for (const auto& [item, x] : row) {
    const auto r = reference.find(item);
    if (r != reference.end() && std::isfinite(x) && std::isfinite(r->second)) d.push_back(x - r->second);
  }
  out.paired = d.size();
  if (d.empty()) return out;
  double sum = 0.0;
  for (double x : d) sum += x;
  out.mean = sum / static_cast<double>(d.size());
  out.ci = stats::bootstrap_mean_ci(d, seed, stats::kBootstrapResamples, 1.0 - kStatsAlpha);
  out.test = stats::wilcoxon_signed_rank(d);
  return out;
}

const std::map<std::size_t, double>& headline_by_item(const RowSummary& r, const TableModel& t) {
  if (t.own) return r.optimum_by_item;
  static const std::map<std::size_t, double> none;
  const auto it = r.metric_by_item.find(t.headline);
  return it == r.metric_by_item.end() ? none : it->second;
}

void add_statistics(TableModel& t) {
  for (auto& row : t.rows) {
    const std::vector<double> v = finite_values(headline_by_item(*row.summary, t));
    row.uncertainty.ci =
        stats::bootstrap_mean_ci(v, statistics_seed(t.master_seed, block_name(t, row)), stats::kBootstrapResamples, 1.0 - kStatsAlpha);
    if (!v.empty()) row.uncertainty.spread = stats::median_iqr(v);
  }
  for (const auto& block : blocks_of(t)) {
    paired_with_best(t, block);
    rank_block(t, block);
  }
  agreement_with_thesis(t);
}

}  // namespace imubench::engine
