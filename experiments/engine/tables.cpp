#include "experiments/engine/tables.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <set>

#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

fs::path reference_dir() { return fs::path(IMUBENCH_SOURCE_DIR) / "results" / "reference" / "thesis"; }

namespace {

const std::set<std::string> kKeyColumns{"method", "detector", "variant", "algorithm", "optimizer"};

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
};

Reference load_reference(const std::string& stem) {
  Reference r;
  r.table = read_csv_file((reference_dir() / (stem + ".csv")).string());
  std::size_t k = 0;
  while (k < r.table.header.size() && kKeyColumns.count(r.table.header[k])) r.key_columns.push_back(r.table.header[k++]);
  for (std::size_t c = k; c < r.table.header.size(); ++c) {
    const std::string& h = r.table.header[c];
    if (r.mean_col < 0 && (h.size() > 5 && h.compare(h.size() - 5, 5, "_mean") == 0)) {
      r.mean_col = static_cast<int>(c);
      const std::string sd = h.substr(0, h.size() - 5) + "_sd";
      r.sd_col = r.table.column(sd);
      if (r.sd_col < 0 && h.rfind("mean_", 0) == 0) r.sd_col = r.table.column("sd_" + h.substr(5));
    }
  }
  if (r.mean_col < 0) {  // e.g. mean_error_g / sd_error_g, or a single-value column (rmse_deg)
    for (std::size_t c = k; c < r.table.header.size() && r.mean_col < 0; ++c) {
      const std::string& h = r.table.header[c];
      if (h.rfind("mean_", 0) == 0) {
        r.mean_col = static_cast<int>(c);
        r.sd_col = r.table.column("sd_" + h.substr(5));
      }
    }
    if (r.mean_col < 0 && k < r.table.header.size()) r.mean_col = static_cast<int>(k);
  }
  return r;
}

std::string pm(const Stat& s, int digits = 4) {
  if (!std::isfinite(s.mean)) return "failed";
  return fmt::format("{:.{}g} ± {:.{}g}", s.mean, digits, std::isfinite(s.sd) ? s.sd : 0.0, digits > 1 ? digits - 1 : 1);
}

std::string strip(const std::string& q) { return q.rfind("param:", 0) == 0 ? q.substr(6) : q; }

std::string tex_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '_' || c == '%' || c == '&' || c == '#') o += '\\';
    o += c;
  }
  return o;
}

/// Per-trial gain of a row over its baseline, paired by work item: 100 (m_base - m_row) / m_base
/// (sign flipped when larger is better), so a positive value always means the row is better.
struct Improvement {
  Stat pct;
  std::size_t worse = 0, paired = 0;
};

Improvement improvement_of(const RowSummary& row, const RowSummary& base, bool larger_is_better) {
  std::vector<double> pct;
  Improvement out;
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

// One row per (cell, proposal = first key column), at the place of the group's first row (spec-detection
// §3/§5): the variant the reference table prints (the thesis's; the first such row in config order),
// or without one the group's first row; `best` maps it to the group's row of the best per-trial
// optimum mean (rows without a number lose to any with one).
struct ProposalRows {
  std::vector<const RowSummary*> shown;
  std::map<const RowSummary*, const RowSummary*> best;
};
ProposalRows proposal_rows(const std::vector<const RowSummary*>& sel, const Reference* ref, bool larger_better) {
  auto mean = [](const RowSummary* r) { return r->optimum.empty() ? NAN : r->optimum.front().second.mean; };
  auto better = [&](const RowSummary* a, const RowSummary* b) {  // a strictly better than b
    const double ma = mean(a), mb = mean(b);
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

}  // namespace

void render_tables(const fs::path& dir, const ExperimentConfig& cfg, const std::vector<RowSummary>& all_rows,
                   const std::map<std::string, std::vector<RowSummary>>& table_rows) {
  std::vector<TableSpec> specs = cfg.tables;
  if (specs.empty()) specs.push_back(TableSpec::named(cfg.name, "beyond"));
  const std::string run_id = fs::exists(dir / "manifest.json") ? manifest_id(dir) : "unknown";
  // Calibration: evaluations the coverage check warned about (spec-calibration §6), per label.
  std::map<std::string, std::set<std::string>> poor_coverage;
  if (fs::exists(dir / "trials.csv")) {
    const CsvTable t = read_csv_file((dir / "trials.csv").string());
    const int c_label = t.column("label"), c_item = t.column("item"), c_status = t.column("status");
    if (c_label >= 0 && c_item >= 0 && c_status >= 0)
      for (const auto& row : t.rows)
        if (row[c_status].rfind("warning:poor_coverage", 0) == 0) poor_coverage[row[c_label]].insert(row[c_item]);
  }
  for (const auto& spec : specs) {
    const auto subset = table_rows.find(spec.stem);
    const std::vector<RowSummary>& rows = subset == table_rows.end() ? all_rows : subset->second;
    // The quantity shown as ours: the config's metric (every row's first optimum quantity), or
    // another metric of the same optimum.
    const bool own = spec.metric.empty() || spec.metric == cfg.metric;
    const std::string headline = own ? cfg.metric : spec.metric;
    auto head_of = [&](const RowSummary& r) {
      if (own) return r.optimum.empty() ? Stat{} : r.optimum.front().second;
      for (const auto& [name, st] : r.optimum)
        if (name == headline) return st;
      return Stat{};
    };
    if (!own && std::none_of(rows.begin(), rows.end(), [&](const RowSummary& r) { return head_of(r).n + head_of(r).n_failed > 0; }))
      throw std::runtime_error(cfg.path + ": table '" + spec.stem + "': metric '" + headline + "' is not a metric of this run");
    std::optional<Reference> ref;
    if (!spec.reference.empty()) ref = load_reference(spec.reference);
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
    const bool multi_cell = !spec.cell && cfg.cells.size() > 1;
    const bool larger_better = cfg.study == "detection";
    ProposalRows proposals;
    if (spec.best_variant) {
      proposals = proposal_rows(sel, ref ? &*ref : nullptr, larger_better);
      sel = proposals.shown;
    }
    auto thesis_of = [&](const RowSummary& r) {
      std::pair<std::string, std::string> th;
      if (ref && own)  // the reference's numbers are the config metric's
        if (const auto* row = ref->find(r.reference_key)) {
          th.first = ref->mean_col >= 0 ? (*row)[static_cast<std::size_t>(ref->mean_col)] : "";
          th.second = ref->sd_col >= 0 ? (*row)[static_cast<std::size_t>(ref->sd_col)] : "";
        }
      return th;
    };
    // The baseline of a row (same cell) when the table asks for its improvement.
    auto baseline_of = [&](const RowSummary& r) -> const RowSummary* {
      for (const auto& [row_label, base_label] : spec.improvement)
        if (row_label == r.label)
          for (const auto& b : rows)
            if (b.label == base_label && b.cell == r.cell) return &b;
      return nullptr;
    };
    const bool any_improvement = !spec.improvement.empty();
    // The INMED 2014 layout: one column per baseline, rows non-gated / gated / improvement %; further
    // rows sharing a baseline (e.g. G-KF (RQ)) listed below it.
    auto improvement_block = [&] {
      auto with_thesis = [&](const RowSummary& r) {
        const auto [m, sd] = thesis_of(r);
        return pm(r.optimum.front().second) + (m.empty() ? "" : " (" + m + (sd.empty() ? "" : " ± " + sd) + ")");
      };
      std::vector<std::pair<const RowSummary*, const RowSummary*>> cols, below;
      for (const auto& [row_label, base_label] : spec.improvement)
        for (const auto* r : sel) {
          if (r->label != row_label) continue;
          const RowSummary* b = baseline_of(*r);
          if (b == nullptr) continue;
          const bool taken = std::any_of(cols.begin(), cols.end(), [&](const auto& c) { return c.second == b; });
          (taken ? below : cols).emplace_back(r, b);
        }
      if (cols.empty()) return std::string();
      std::string h = "| |", rule = "|---|", l1 = "| non-gated |", l2 = "| gated |", l3 = "| improvement % |", l4 = "| trials worse |";
      auto cell = [&](const RowSummary& r) { return multi_cell ? " (" + r.cell_label + ")" : std::string(); };
      for (const auto& [r, b] : cols) {
        const Improvement imp = improvement_of(*r, *b, larger_better);
        const std::string pub = published_gain(thesis_of(*r).first, thesis_of(*b).first, larger_better);
        h += " " + b->label + cell(*b) + " |";
        rule += "---|";
        l1 += " " + with_thesis(*b) + " |";
        l2 += " " + r->label + ": " + with_thesis(*r) + " |";
        l3 += " " + (imp.pct.n ? pm(imp.pct, 3) : std::string("failed")) + (pub.empty() ? "" : " (" + pub + ")") + " |";
        l4 += fmt::format(" {}/{} |", imp.worse, imp.paired);
      }
      std::string out = "\nGating gain as the paper prints it: per trial 100 (m − m_G) / m of the two rows' per-trial optima, mean ± sd "
                        "over trials; in parentheses the published values (for the improvement: computed from the published means, "
                        "since the paper's per-recording numbers are not available).\n\n";
      out += h + "\n" + rule + "\n" + l1 + "\n" + l2 + "\n" + l3 + "\n" + l4 + "\n";
      for (const auto& [r, b] : below) {
        const Improvement imp = improvement_of(*r, *b, larger_better);
        out += fmt::format("\n{}{} vs {}: {}, improvement {} %, worse on {}/{} trials.\n", r->label, cell(*r), b->label, with_thesis(*r),
                           imp.pct.n ? pm(imp.pct, 3) : std::string("failed"), imp.worse, imp.paired);
      }
      return out;
    };
    // Columns: key columns, (cell), ours_mean, ours_sd, every other optimum quantity as NAME_mean/NAME_sd,
    // tagp, held-out, counts, thesis.
    std::vector<std::string> keys = ref ? ref->key_columns : std::vector<std::string>{"algorithm"};
    std::vector<std::string> quantities;
    for (const auto* r : sel)
      for (std::size_t q = own ? 1 : 0; q < r->optimum.size(); ++q)
        if (const auto& name = r->optimum[q].first;
            (own || name != headline) && std::find(quantities.begin(), quantities.end(), name) == quantities.end())
          quantities.push_back(name);
    std::vector<std::string> header = keys;
    if (multi_cell) header.push_back("cell");
    header.insert(header.end(), {"ours_mean", "ours_sd"});
    for (const auto& q : quantities) header.insert(header.end(), {strip(q) + "_mean", strip(q) + "_sd"});
    bool any_transfer = false;
    for (const auto* r : sel) any_transfer = any_transfer || (own && !r->transfer.empty());
    header.insert(header.end(), {"tagp_mean", "tagp_sd", "tagp_params", "heldout_mean", "heldout_sd"});
    if (any_transfer) header.insert(header.end(), {"transfer_mean", "transfer_sd", "transfer_corr_mean", "transfer_params"});
    header.insert(header.end(), {"n_trials", "n_failed", "thesis_mean", "thesis_sd"});
    if (spec.best_variant) header.insert(header.end(), {"best_variant", "best_variant_mean", "best_variant_sd"});
    if (any_improvement)
      header.insert(header.end(), {"improvement_vs", "improvement_pct_mean", "improvement_pct_sd", "n_worse", "thesis_means_improvement_pct"});
    std::string csv = csv_line(header);
    std::string md = fmt::format("# {}\n\n", spec.title);
    if (own)
      md += fmt::format("Metric: `{}` ({}), per-trial optimum mean ± sd over trials; TAGP = one global parameter set for all "
                        "trials{}.\n\n",
                        cfg.metric, cfg.study == "detection" ? "larger is better" : "smaller is better",
                        cfg.split == "half" ? "; held out: tuned on the first half of the trials, scored on the second"
                        : cfg.split == "loo" ? "; held out: leave one trial out" : "");
    else
      md += fmt::format("Metric: `{}`, mean ± sd over trials at each trial's `{}` optimum (its parameters); TAGP, held-out and "
                        "transfer scores are `{}`'s and not shown.\n\n",
                        headline, cfg.metric, cfg.metric);
    md += "| " + fmt::format("{}", fmt::join(keys, " | ")) + (multi_cell ? " | cell" : "") +
          (ref && own ? " | ours | thesis" : " | ours") + " | optimal parameters | TAGP | held out |" +
          (any_transfer ? " transfer (synthetic TAGP) |" : "") + " failed/total |" +
          (any_improvement ? " improvement % (worse/paired) |" : "") + (spec.best_variant ? " our best variant |" : "") + "\n|";
    for (std::size_t i = 0; i < keys.size() + (multi_cell ? 1 : 0) + (ref && own ? 6 : 5) + (any_transfer ? 1 : 0) + (any_improvement ? 1 : 0) +
                                (spec.best_variant ? 1 : 0);
         ++i)
      md += "---|";
    md += "\n";
    std::string tex = "\\begin{tabular}{l" + std::string(keys.size() + (multi_cell ? 1 : 0), 'l') + (any_improvement ? "lllll" : "llll") +
                      "}\n\\hline\n";
    tex += tex_escape(fmt::format("{}", fmt::join(keys, " & "))) + (multi_cell ? " & cell" : "") + " & ours & thesis & TAGP & failed/total" +
           (any_improvement ? " & improvement \\%" : "") + " \\\\\n\\hline\n";
    for (const auto* r : sel) {
      std::vector<std::string> f;
      for (std::size_t k = 0; k < keys.size(); ++k) f.push_back(k < r->key.size() ? r->key[k] : "");
      if (multi_cell) f.push_back(r->cell_label);
      const Stat head = head_of(*r);
      f.push_back(fmt_num(head.mean));
      f.push_back(fmt_num(head.sd));
      std::string params_md;
      for (const auto& q : quantities) {
        Stat s;
        for (const auto& [name, st] : r->optimum)
          if (name == q) s = st;
        f.push_back(s.n + s.n_failed ? fmt_num(s.mean) : "");
        f.push_back(s.n + s.n_failed ? fmt_num(s.sd) : "");
        if (q.rfind("param:", 0) == 0 && s.n) params_md += (params_md.empty() ? "" : ", ") + strip(q) + " = " + pm(s, 3);
      }
      Stat tg, ho;
      for (const auto& [name, st] : r->tagp)
        if (own && name == cfg.metric) tg = st;
      for (const auto& [name, st] : r->heldout)
        if (own && name == cfg.metric) ho = st;
      std::string tp;
      if (own)
        for (const auto& [k, v] : r->tagp_params) tp += (tp.empty() ? "" : ";") + k + "=" + fmt_num(v);
      f.insert(f.end(), {tg.n ? fmt_num(tg.mean) : "", tg.n ? fmt_num(tg.sd) : "", tp, ho.n ? fmt_num(ho.mean) : "",
                         ho.n ? fmt_num(ho.sd) : ""});
      Stat tr, trc;
      for (const auto& [name, st] : r->transfer) {
        if (own && name == cfg.metric) tr = st;
        if (own && name == "correlation") trc = st;
      }
      if (any_transfer)
        f.insert(f.end(), {tr.n ? fmt_num(tr.mean) : "", tr.n ? fmt_num(tr.sd) : "", trc.n ? fmt_num(trc.mean) : "", r->transfer_params});
      f.insert(f.end(), {std::to_string(r->n_trials), std::to_string(head.n_failed)});
      const auto [th_mean, th_sd] = thesis_of(*r);
      f.push_back(th_mean);
      f.push_back(th_sd);
      std::string best_md;
      if (spec.best_variant) {
        const RowSummary* b = proposals.best.at(r);
        const std::string variant = b->key.size() > 1 ? b->key[1] : "";
        const Stat& bs = b->optimum.front().second;
        f.insert(f.end(), {variant, fmt_num(bs.mean), fmt_num(bs.sd)});
        best_md = b == r ? " same |" : fmt::format(" {}: {} |", variant.empty() ? b->label : variant, pm(bs));
      }
      std::string imp_md, imp_tex;
      if (any_improvement) {
        if (const RowSummary* base = baseline_of(*r)) {
          const Improvement imp = improvement_of(*r, *base, larger_better);
          f.insert(f.end(), {base->label, imp.pct.n ? fmt_num(imp.pct.mean) : "", imp.pct.n ? fmt_num(imp.pct.sd) : "",
                             std::to_string(imp.worse), published_gain(th_mean, thesis_of(*base).first, larger_better)});
          imp_md = fmt::format(" {} vs {} ({}/{}) |", imp.pct.n ? pm(imp.pct, 3) : "failed", base->label, imp.worse, imp.paired);
          imp_tex = " & " + tex_escape(fmt::format("{} vs {}", imp.pct.n ? pm(imp.pct, 3) : "failed", base->label));
        } else {
          f.insert(f.end(), {"", "", "", "", ""});
          imp_md = " — |";
          imp_tex = " & --";
        }
      }
      csv += csv_line(f);
      const std::string thesis = th_mean.empty() ? "—" : th_mean + (th_sd.empty() ? "" : " ± " + th_sd);
      std::string key_md;
      for (std::size_t k = 0; k < keys.size(); ++k) key_md += (k ? " | " : "") + (k < r->key.size() ? r->key[k] : "");
      std::string tr_md;
      if (any_transfer) {
        std::string trp = r->transfer_params;
        for (auto& ch : trp)
          if (ch == ';') ch = ' ';
        tr_md = tr.n ? fmt::format(" {} ({}) |", pm(tr), trp) : std::string(" — |");
      }
      md += fmt::format("| {}{} | {}{} | {} | {} | {} |{} {}/{} |{}{}\n", key_md, multi_cell ? " | " + r->cell_label : "", pm(head),
                        ref && own ? " | " + thesis : "", params_md.empty() ? "—" : params_md, tg.n ? pm(tg) : "—", ho.n ? pm(ho) : "—", tr_md,
                        head.n_failed, r->n_trials, imp_md, best_md);
      tex += tex_escape(key_md) + (multi_cell ? " & " + tex_escape(r->cell_label) : "") + " & " + pm(head) + " & " + thesis + " & " +
             (tg.n ? pm(tg) : "--") + fmt::format(" & {}/{}{} \\\\\n", head.n_failed, r->n_trials, imp_tex);
    }
    tex += "\\hline\n\\end{tabular}\n";
    if (any_improvement) md += improvement_block();
    md += fmt::format("\nSource: `{}` ({} trials per cell, master seed {}); run {}, config hash {}.", display_path(cfg.path), cfg.trials, cfg.master_seed,
                      run_id, hash_hex(cfg.text));
    if (!spec.recordings.empty())
      md += fmt::format(" This table: the run's recordings {}, summarised on their own (TAGP and held out among them).",
                        fmt::join(spec.recordings, ", "));
    if (cfg.source_kind == "synth")
      md += " Signals from the imubench synthesizer — a RECONSTRUCTION: the thesis's generator was never published.";
    if (!spec.footnote.empty()) md += "\n\n" + spec.footnote;
    if (!poor_coverage.empty()) {
      md += "\n\nwarning{poor_coverage} (coverage check, experiments/coverage_thresholds.toml; the fit still ran), work items per row:";
      for (const auto& [label, items] : poor_coverage) md += fmt::format(" {} {};", label, items.size());
    }
    md += "\n";
    write_file_atomic(dir / "tables" / (spec.stem + ".csv"), csv);
    write_file_atomic(dir / "tables" / (spec.stem + ".md"), md);
    write_file_atomic(dir / "tables" / (spec.stem + ".tex"), tex);
  }
  // Which tables are published where (read by scripts/reproduce.sh).
  std::string pub = csv_line({"stem", "publish"});
  for (const auto& spec : specs) pub += csv_line({spec.stem, spec.publish});
  write_file_atomic(dir / "tables" / "publish.csv", pub);
}

}  // namespace imubench::engine
