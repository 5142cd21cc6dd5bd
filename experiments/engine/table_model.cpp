#include "experiments/engine/table_model.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <set>

#include "experiments/engine/files.hpp"
#include "experiments/engine/table_stats.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

const std::set<std::string> kKeyColumns{"method", "detector", "variant", "algorithm", "optimizer"};

/// A published table: its key columns, then its headline mean (and sd) column.
struct Reference {
  std::vector<std::string> key_columns;
  int mean_col = -1, sd_col = -1;
  CsvTable table;
  const std::vector<std::string>* find(const std::vector<std::string>& key) const {
    for (const auto& row : table.rows) {
      bool eq = true;
      for (std::size_t k = 0; k < key_columns.size(); ++k) eq = eq && k < key.size() && row[k] == key[k];
      if (eq) return &row;
    }
    return nullptr;
  }
  Published published(const std::vector<std::string>& key) const {
    Published p;
    if (const auto* row = find(key)) {
      p.mean = mean_col >= 0 ? (*row)[static_cast<std::size_t>(mean_col)] : "";
      p.sd = sd_col >= 0 ? (*row)[static_cast<std::size_t>(sd_col)] : "";
    }
    return p;
  }
};

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

Reference load_reference(const fs::path& dir, const std::string& stem) {
  Reference r;
  r.table = read_csv_file((dir / (stem + ".csv")).string());
  const auto& h = r.table.header;
  std::size_t k = 0;
  while (k < h.size() && kKeyColumns.count(h[k])) r.key_columns.push_back(h[k++]);
  for (std::size_t c = k; c < h.size() && r.mean_col < 0; ++c)
    if (ends_with(h[c], "_mean")) {
      r.mean_col = static_cast<int>(c);
      r.sd_col = r.table.column(h[c].substr(0, h[c].size() - 5) + "_sd");
      if (r.sd_col < 0 && h[c].rfind("mean_", 0) == 0) r.sd_col = r.table.column("sd_" + h[c].substr(5));
    }
  for (std::size_t c = k; c < h.size() && r.mean_col < 0; ++c)  // mean_error_g / sd_error_g
    if (h[c].rfind("mean_", 0) == 0) {
      r.mean_col = static_cast<int>(c);
      r.sd_col = r.table.column("sd_" + h[c].substr(5));
    }
  if (r.mean_col < 0 && k < h.size()) r.mean_col = static_cast<int>(k);  // a single-value column (rmse_deg)
  return r;
}

Improvement improvement_of(const RowSummary& row, const RowSummary& base, bool larger_is_better) {
  std::vector<double> pct;
  Improvement out;
  out.baseline = &base;
  for (const auto& [item, m] : row.optimum_by_item) {
    const auto b = base.optimum_by_item.find(item);
    if (b == base.optimum_by_item.end()) continue;
    ++out.paired;
    const double gain = larger_is_better ? m - b->second : b->second - m;
    pct.push_back(100.0 * gain / b->second);  // NaN when either failed: counted as failed by the Stat
    if (gain < 0) ++out.worse;
  }
  double sum = 0, ss = 0;
  for (double x : pct)
    if (std::isfinite(x)) {
      sum += x;
      ++out.pct.n;
    }
  out.pct.n_failed = pct.size() - out.pct.n;
  if (out.pct.n > 0) {
    out.pct.mean = sum / static_cast<double>(out.pct.n);
    for (double x : pct)
      if (std::isfinite(x)) ss += (x - out.pct.mean) * (x - out.pct.mean);
    out.pct.sd = out.pct.n > 1 ? std::sqrt(ss / static_cast<double>(out.pct.n - 1)) : 0.0;
  }
  return out;
}

/// The same gain from two published means (the paper prints per-recording means we do not have).
std::string published_gain(const std::string& row_mean, const std::string& base_mean, bool larger_is_better) {
  if (row_mean.empty() || base_mean.empty()) return "";
  const double r = std::stod(row_mean), b = std::stod(base_mean);
  return fmt::format("{:.1f}", 100.0 * (larger_is_better ? r - b : b - r) / b);
}

double headline_mean(const RowSummary* r) { return r->optimum.empty() ? NAN : r->optimum.front().second.mean; }

/// One row per (cell, proposal = first key column), at the place of the group's first row: the
/// variant the reference table prints (the thesis's; the first such row in config order), or
/// without one the group's first row; `best` maps it to the group's row of the best per-trial
/// optimum mean (rows without a number lose to any with one).
struct ProposalRows {
  std::vector<const RowSummary*> shown;
  std::map<const RowSummary*, const RowSummary*> best;
};
ProposalRows proposal_rows(const std::vector<const RowSummary*>& sel, const Reference* ref, bool larger_better) {
  auto better = [&](const RowSummary* a, const RowSummary* b) {  // a strictly better than b
    const double ma = headline_mean(a), mb = headline_mean(b);
    if (std::isnan(ma)) return false;
    if (std::isnan(mb)) return true;
    return larger_better ? ma > mb : ma < mb;
  };
  auto printed = [&](const RowSummary* r) { return ref != nullptr && ref->find(r->reference_key) != nullptr; };
  ProposalRows out;
  std::vector<const RowSummary*> best;
  std::map<std::pair<std::size_t, std::string>, std::size_t> slot;
  for (const RowSummary* r : sel) {
    const auto key = std::make_pair(r->cell, r->key.empty() ? r->label : r->key.front());
    const auto it = slot.find(key);
    if (it == slot.end()) {
      slot.emplace(key, out.shown.size());
      out.shown.push_back(r);
      best.push_back(r);
      continue;
    }
    if (!printed(out.shown[it->second]) && printed(r)) out.shown[it->second] = r;
    if (better(r, best[it->second])) best[it->second] = r;
  }
  for (std::size_t i = 0; i < out.shown.size(); ++i) out.best[out.shown[i]] = best[i];
  return out;
}

std::vector<const RowSummary*> selected_rows(const TableSpec& spec, const std::vector<RowSummary>& rows) {
  std::vector<const RowSummary*> sel;
  auto shown = [&](const RowSummary& r) { return !spec.cell || r.cell == *spec.cell; };
  if (spec.rows.empty()) {
    for (const auto& r : rows)
      if (shown(r)) sel.push_back(&r);
  } else {
    for (const auto& label : spec.rows)
      for (const auto& r : rows)
        if (shown(r) && r.label == label) sel.push_back(&r);
  }
  return sel;
}

/// The baseline of a row (same cell) when the table asks for its improvement.
const RowSummary* baseline_of(const TableSpec& spec, const RowSummary& r, const std::vector<RowSummary>& rows) {
  for (const auto& [row_label, base_label] : spec.improvement)
    if (row_label == r.label)
      for (const auto& b : rows)
        if (b.label == base_label && b.cell == r.cell) return &b;
  return nullptr;
}

/// INMED 2014's layout: one column per baseline; further rows sharing a baseline listed below.
void improvement_layout(TableModel& t) {
  for (const auto& [row_label, base_label] : t.spec.improvement)
    for (const auto& row : t.rows) {
      if (row.summary->label != row_label || !row.improvement) continue;
      const RowSummary* b = row.improvement->baseline;
      const bool taken = std::any_of(t.improvement_columns.begin(), t.improvement_columns.end(),
                                     [&](const TableRow* c) { return c->improvement->baseline == b; });
      (taken ? t.improvement_below : t.improvement_columns).push_back(&row);
    }
}

/// The shown headline of a row: the run metric's optimum (the optimum's first quantity), or the
/// table's metric at the same optimum.
Stat head_of(const RowSummary& r, const TableModel& t) {
  if (t.own) return r.optimum.empty() ? Stat{} : r.optimum.front().second;
  for (const auto& [name, st] : r.optimum)
    if (name == t.headline) return st;
  return Stat{};
}

TableModel build_table(const TableInputs& in, const TableSpec& spec, const std::vector<RowSummary>& rows) {
  const ExperimentConfig& cfg = *in.cfg;
  TableModel t;
  t.spec = spec;
  t.metric = in.metric;
  t.own = spec.metric.empty() || spec.metric == in.metric;
  t.headline = t.own ? in.metric : spec.metric;
  if (!t.own && std::none_of(rows.begin(), rows.end(), [&](const RowSummary& r) {
        const Stat s = head_of(r, t);
        return s.n + s.n_failed > 0;
      }))
    throw std::runtime_error(cfg.path + ": table '" + spec.stem + "': metric '" + t.headline + "' is not a metric of this run");
  t.larger_is_better = in.larger_is_better;
  t.multi_cell = !spec.cell && cfg.cells.size() > 1;
  t.split = cfg.split;
  t.source_path = display_path(cfg.path);
  t.source_kind = cfg.source_kind;
  t.trials = in.trials;
  t.master_seed = cfg.master_seed;
  t.run_id = in.run_id;
  t.config_hash = hash_hex(cfg.text);
  t.poor_coverage = in.poor_coverage;
  std::optional<Reference> ref;
  if (!spec.reference.empty()) ref = load_reference(in.reference_dir, spec.reference);
  t.has_reference = ref.has_value() && t.own;  // the reference's numbers are the run metric's
  t.key_columns = ref ? ref->key_columns : std::vector<std::string>{"algorithm"};
  std::vector<const RowSummary*> sel = selected_rows(spec, rows);
  ProposalRows proposals;
  if (spec.best_variant) {
    proposals = proposal_rows(sel, ref ? &*ref : nullptr, t.larger_is_better);
    sel = proposals.shown;
  }
  t.any_improvement = !spec.improvement.empty();
  for (const RowSummary* r : sel) {
    TableRow row;
    row.summary = r;
    row.head = head_of(*r, t);
    if (t.has_reference) row.thesis = ref->published(r->reference_key);
    if (spec.best_variant) row.best_variant = proposals.best.at(r);
    if (t.any_improvement)
      if (const RowSummary* base = baseline_of(spec, *r, rows)) {
        row.improvement = improvement_of(*r, *base, t.larger_is_better);
        if (t.has_reference) row.improvement->baseline_thesis = ref->published(base->reference_key);
        row.improvement->published = published_gain(row.thesis.mean, row.improvement->baseline_thesis.mean, t.larger_is_better);
      }
    t.any_transfer = t.any_transfer || (t.own && !r->transfer.empty());
    for (std::size_t q = t.own ? 1 : 0; q < r->optimum.size(); ++q)
      if (const auto& name = r->optimum[q].first;
          (t.own || name != t.headline) && std::find(t.quantities.begin(), t.quantities.end(), name) == t.quantities.end())
        t.quantities.push_back(name);
    t.rows.push_back(std::move(row));
  }
  if (t.any_improvement) improvement_layout(t);
  for (const auto& e : cfg.algorithms)
    if (e.in_every_table && std::any_of(t.rows.begin(), t.rows.end(), [&](const TableRow& r) { return r.summary->label == e.label; }))
      t.added_rows.push_back(e.label);
  add_statistics(t);
  return t;
}

}  // namespace

std::vector<TableModel> build_tables(const TableInputs& in, const std::vector<RowSummary>& rows,
                                     const std::map<std::string, std::vector<RowSummary>>& subsets) {
  std::vector<TableSpec> specs = in.cfg->tables;
  if (specs.empty()) specs.push_back(TableSpec::named(in.cfg->name, "beyond"));
  std::vector<TableModel> out;
  for (const auto& spec : specs) {
    const auto subset = subsets.find(spec.stem);
    out.push_back(build_table(in, spec, subset == subsets.end() ? rows : subset->second));
  }
  return out;
}

}  // namespace imubench::engine
