#include "experiments/engine/table_writers.hpp"

#include <fmt/format.h>

#include "experiments/engine/files.hpp"
#include "experiments/engine/table_stats.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

std::string pm(const Stat& s, int digits = 4) {
  if (!std::isfinite(s.mean)) return "failed";
  return fmt::format("{:.{}g} ± {:.{}g}", s.mean, digits, std::isfinite(s.sd) ? s.sd : 0.0, digits > 1 ? digits - 1 : 1);
}

std::string strip(const std::string& q) { return q.rfind("param:", 0) == 0 ? q.substr(6) : q; }

Stat stat_named(const std::vector<std::pair<std::string, Stat>>& xs, const std::string& name) {
  Stat s;
  for (const auto& [n, st] : xs)
    if (n == name) s = st;
  return s;
}

/// The numbers a row shows in every format (TAGP, held out and transfer only where the table shows
/// the run's own metric).
struct RowView {
  const RowSummary& r;
  const Stat& head;
  Stat tagp, heldout, transfer, transfer_corr;
  std::string tagp_params;
  RowView(const TableRow& row, const TableModel& t) : r(*row.summary), head(row.head) {
    if (!t.own) return;
    tagp = stat_named(r.tagp, t.metric);
    heldout = stat_named(r.heldout, t.metric);
    transfer = stat_named(r.transfer, t.metric);
    transfer_corr = stat_named(r.transfer, "correlation");
    for (const auto& [k, v] : r.tagp_params) tagp_params += (tagp_params.empty() ? "" : ";") + k + "=" + fmt_num(v);
  }
};

std::string if_n(const Stat& s, double v) { return s.n ? fmt_num(v) : ""; }
std::string improvement_pm(const Improvement& imp) { return imp.pct.n ? pm(imp.pct, 3) : std::string("failed"); }
std::string thesis_text(const Published& p) { return p.mean.empty() ? "—" : p.mean + (p.sd.empty() ? "" : " ± " + p.sd); }
std::string with_thesis(const RowSummary& r, const Published& p) {
  return pm(r.optimum.front().second) + (p.mean.empty() ? "" : " (" + p.mean + (p.sd.empty() ? "" : " ± " + p.sd) + ")");
}
std::string key_text(const TableModel& t, const RowSummary& r, const char* sep) {
  std::string s;
  for (std::size_t k = 0; k < t.key_columns.size(); ++k) s += (k ? sep : "") + (k < r.key.size() ? r.key[k] : "");
  return s;
}

std::string num_or_empty(double v) { return std::isfinite(v) ? fmt_num(v) : ""; }
std::string g4(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "—"; }
std::string interval_text(const stats::Interval& ci) { return std::isfinite(ci.lo) ? fmt::format("[{}, {}]", g4(ci.lo), g4(ci.hi)) : ""; }
std::string p_text(double p) { return std::isfinite(p) ? fmt::format("{:.2g}", p) : "—"; }
std::string median_iqr_text(const stats::Spread& s) { return fmt::format("{} [{}, {}]", g4(s.median), g4(s.q1), g4(s.q3)); }
/// Δ vs best with its interval, or `none` without a paired value.
std::string diff_text(const RowUncertainty& u, bool paired, const char* none) {
  return paired && u.vs_best.paired ? fmt::format("{:+.4g} {}", u.vs_best.mean, interval_text(u.vs_best.ci)) : none;
}

const std::vector<std::string>& uncertainty_header() {
  static const std::vector<std::string> h{"ci95_lo",
                                          "ci95_hi",
                                          "median",
                                          "q1",
                                          "q3",
                                          "best_row",
                                          "diff_vs_best_mean",
                                          "diff_vs_best_ci95_lo",
                                          "diff_vs_best_ci95_hi",
                                          "n_paired",
                                          "wilcoxon_p",
                                          "wilcoxon_p_holm",
                                          "vs_best"};
  return h;
}

std::vector<std::string> uncertainty_fields(const TableRow& row) {
  const RowUncertainty& u = row.uncertainty;
  const PairedDifference& d = u.vs_best;
  const bool paired = u.best != nullptr && u.best != row.summary;
  return {num_or_empty(u.ci.lo),
          num_or_empty(u.ci.hi),
          num_or_empty(u.spread.median),
          num_or_empty(u.spread.q1),
          num_or_empty(u.spread.q3),
          u.best ? u.best->label : "",
          paired ? num_or_empty(d.mean) : "",
          paired ? num_or_empty(d.ci.lo) : "",
          paired ? num_or_empty(d.ci.hi) : "",
          paired ? std::to_string(d.paired) : "",
          paired ? num_or_empty(d.test.p) : "",
          paired ? num_or_empty(u.p_holm) : "",
          u.mark};
}

}  // namespace

std::string tex_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '\\')
      o += "\\textbackslash{}";
    else if (c == '~')
      o += "\\textasciitilde{}";
    else if (c == '^')
      o += "\\textasciicircum{}";
    else if (c == '_' || c == '%' || c == '&' || c == '#' || c == '$' || c == '{' || c == '}')
      o += std::string("\\") + c;
    else
      o += c;
  }
  return o;
}

std::string table_csv(const TableModel& t) {
  std::vector<std::string> header = t.key_columns;
  if (t.multi_cell) header.push_back("cell");
  header.insert(header.end(), {"ours_mean", "ours_sd"});
  // A varied parameter is `param_NAME_*`: a parameter may share its name with a metric (the
  // detectors' threshold is both).
  for (const auto& q : t.quantities) {
    const std::string c = q.rfind("param:", 0) == 0 ? "param_" + strip(q) : q;
    header.insert(header.end(), {c + "_mean", c + "_sd"});
  }
  header.insert(header.end(), {"tagp_mean", "tagp_sd", "tagp_params", "heldout_mean", "heldout_sd"});
  if (t.any_transfer) header.insert(header.end(), {"transfer_mean", "transfer_sd", "transfer_corr_mean", "transfer_params"});
  header.insert(header.end(), {"n_trials", "n_failed", "thesis_mean", "thesis_sd"});
  header.insert(header.end(), uncertainty_header().begin(), uncertainty_header().end());
  if (t.spec.best_variant) header.insert(header.end(), {"best_variant", "best_variant_mean", "best_variant_sd"});
  if (t.any_improvement)
    header.insert(header.end(),
                  {"improvement_vs", "improvement_pct_mean", "improvement_pct_sd", "n_worse", "thesis_means_improvement_pct"});
  std::string csv = csv_line(header);
  for (const auto& row : t.rows) {
    const RowView v(row, t);
    std::vector<std::string> f;
    for (std::size_t k = 0; k < t.key_columns.size(); ++k) f.push_back(k < v.r.key.size() ? v.r.key[k] : "");
    if (t.multi_cell) f.push_back(v.r.cell_label);
    f.insert(f.end(), {fmt_num(v.head.mean), fmt_num(v.head.sd)});
    for (const auto& q : t.quantities) {
      const Stat s = stat_named(v.r.optimum, q);
      f.push_back(s.n + s.n_failed ? fmt_num(s.mean) : "");
      f.push_back(s.n + s.n_failed ? fmt_num(s.sd) : "");
    }
    f.insert(f.end(), {if_n(v.tagp, v.tagp.mean), if_n(v.tagp, v.tagp.sd), v.tagp_params, if_n(v.heldout, v.heldout.mean),
                       if_n(v.heldout, v.heldout.sd)});
    if (t.any_transfer)
      f.insert(f.end(), {if_n(v.transfer, v.transfer.mean), if_n(v.transfer, v.transfer.sd), if_n(v.transfer_corr, v.transfer_corr.mean),
                         v.r.transfer_params});
    f.insert(f.end(), {std::to_string(v.r.n_trials), std::to_string(v.head.n_failed), row.thesis.mean, row.thesis.sd});
    for (auto& x : uncertainty_fields(row)) f.push_back(std::move(x));
    if (t.spec.best_variant) {
      // The row's own variant is "same" with no numbers (they are the row's); another variant is
      // named by its variant key, or its label when it has none.
      const RowSummary& b = *row.best_variant;
      const Stat& bs = b.optimum.front().second;
      const std::string variant = b.key.size() > 1 && !b.key[1].empty() ? b.key[1] : b.label;
      if (&b == &v.r)
        f.insert(f.end(), {"same", "", ""});
      else
        f.insert(f.end(), {variant, fmt_num(bs.mean), fmt_num(bs.sd)});
    }
    if (t.any_improvement) {
      if (const auto& imp = row.improvement)
        f.insert(f.end(), {imp->baseline->label, if_n(imp->pct, imp->pct.mean), if_n(imp->pct, imp->pct.sd), std::to_string(imp->worse),
                           imp->published});
      else
        f.insert(f.end(), {"", "", "", "", ""});
    }
    csv += csv_line(f);
  }
  return csv;
}

namespace {

/// The INMED 2014 block: one column per baseline, rows non-gated / gated / improvement %.
std::string improvement_block(const TableModel& t) {
  if (t.improvement_columns.empty()) return "";
  auto cell = [&](const RowSummary& r) { return t.multi_cell ? " (" + r.cell_label + ")" : std::string(); };
  std::string h = "| |", rule = "|---|", l1 = "| non-gated |", l2 = "| gated |", l3 = "| improvement % |", l4 = "| trials worse |";
  for (const TableRow* row : t.improvement_columns) {
    const RowSummary& r = *row->summary;
    const Improvement& imp = *row->improvement;
    const RowSummary& b = *imp.baseline;
    h += fmt::format(" {}{} |", b.label, cell(b));
    rule += "---|";
    l1 += fmt::format(" {} |", with_thesis(b, imp.baseline_thesis));
    l2 += fmt::format(" {}: {} |", r.label, with_thesis(r, row->thesis));
    l3 += fmt::format(" {}{} |", improvement_pm(imp), imp.published.empty() ? "" : " (" + imp.published + ")");
    l4 += fmt::format(" {}/{} |", imp.worse, imp.paired);
  }
  std::string out =
      "\nGating gain as the paper prints it: per trial 100 (m − m_G) / m of the two rows' per-trial optima, mean ± sd "
      "over trials; in parentheses the published values (for the improvement: computed from the published means, "
      "since the paper's per-recording numbers are not available).\n\n";
  out += h + "\n" + rule + "\n" + l1 + "\n" + l2 + "\n" + l3 + "\n" + l4 + "\n";
  for (const TableRow* row : t.improvement_below) {
    const RowSummary& r = *row->summary;
    const Improvement& imp = *row->improvement;
    out += fmt::format("\n{}{} vs {}: {}, improvement {} %, worse on {}/{} trials.\n", r.label, cell(r), imp.baseline->label,
                       with_thesis(r, row->thesis), improvement_pm(imp), imp.worse, imp.paired);
  }
  return out;
}

/// Each row's interval, median and quartiles, and its paired comparison with its block's best row.
std::string uncertainty_block(const TableModel& t) {
  std::string md = fmt::format(
      "\nUncertainty over trials (docs/statistics.md): the mean with its 95 % BCa bootstrap interval ({} resamples seeded from "
      "the master seed); median [quartiles]; Δ = row − best row{} on the trials both have (n), with its 95 % interval; p: two-sided "
      "Wilcoxon signed-rank test of Δ, Holm-adjusted over the other rows{}; tied: not distinguishable from the best at α = {}.\n\n",
      stats::kBootstrapResamples, t.multi_cell ? " of the same cell" : "", t.multi_cell ? " of the cell" : "", kStatsAlpha);
  md += "| " + fmt::format("{}", fmt::join(t.key_columns, " | ")) + (t.multi_cell ? " | cell" : "") +
        " | mean [95 % CI] | median [IQR] | Δ vs best [95 % CI] (n) | p (Holm) | vs best |\n|";
  for (std::size_t i = 0; i < t.key_columns.size() + (t.multi_cell ? 1 : 0) + 5; ++i) md += "---|";
  md += "\n";
  for (const auto& row : t.rows) {
    const RowUncertainty& u = row.uncertainty;
    const bool paired = u.best != nullptr && u.best != row.summary;
    const std::string diff = paired && u.vs_best.paired ? fmt::format("{} ({})", diff_text(u, paired, ""), u.vs_best.paired) : "—";
    md += fmt::format("| {}{} | {} {} | {} | {} | {} | {} |\n", key_text(t, *row.summary, " | "),
                      t.multi_cell ? " | " + row.summary->cell_label : "", g4(row.head.mean), interval_text(u.ci),
                      median_iqr_text(u.spread), diff, paired ? p_text(u.p_holm) : "—",
                      u.mark.empty()     ? "—"
                      : u.mark == "best" ? "best"
                      : u.mark == "tied" ? "tied (≈ " + u.best->label + ")"
                                         : u.mark);
  }
  return md;
}

/// Average ranks, Friedman's test and Nemenyi's critical difference of each qualifying block.
std::string ranks_text(const TableModel& t) {
  std::string md;
  for (const RankBlock& b : t.ranks) {
    const stats::Friedman& f = b.friedman;
    std::vector<std::size_t> order(b.rows.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return f.average_rank[x] < f.average_rank[y]; });
    std::string list;
    for (std::size_t k : order)
      list += fmt::format("{}{} {:.2f}", list.empty() ? "" : ", ", t.rows[b.rows[k]].summary->label, f.average_rank[k]);
    md += fmt::format(
        "\nRanks{} over the {} trials all {} rows have (1 = best; docs/statistics.md): Friedman χ²({}) = {:.4g}, p = {}; Nemenyi "
        "critical difference at α = {}: CD = {:.3g} (q_α = {:.4g}): two rows whose average ranks differ by less than CD are not "
        "distinguishable (figure `{}_ranks.png`). Average ranks: {}.\n",
        b.cell_label.empty() ? "" : " (" + b.cell_label + ")", f.blocks, f.methods, f.methods - 1, f.chi2, p_text(f.p), kStatsAlpha, f.cd,
        f.q_alpha, t.spec.stem, list);
  }
  return md;
}

std::string md_row(const TableModel& t, const TableRow& row) {
  const RowView v(row, t);
  std::string params;
  for (const auto& q : t.quantities) {
    const Stat s = stat_named(v.r.optimum, q);
    if (q.rfind("param:", 0) == 0 && s.n) params += (params.empty() ? "" : ", ") + strip(q) + " = " + pm(s, 3);
  }
  std::string transfer;
  if (t.any_transfer) {
    std::string tp = v.r.transfer_params;
    for (auto& ch : tp)
      if (ch == ';') ch = ' ';
    transfer = v.transfer.n ? fmt::format(" {} ({}) |", pm(v.transfer), tp) : std::string(" — |");
  }
  std::string imp_md;
  if (t.any_improvement)
    imp_md = row.improvement ? fmt::format(" {} vs {} ({}/{}) |", improvement_pm(*row.improvement), row.improvement->baseline->label,
                                           row.improvement->worse, row.improvement->paired)
                             : " — |";
  std::string best_md;
  if (t.spec.best_variant) {
    const RowSummary& b = *row.best_variant;
    const std::string variant = b.key.size() > 1 ? b.key[1] : "";
    best_md = &b == &v.r ? " same |" : fmt::format(" {}: {} |", variant.empty() ? b.label : variant, pm(b.optimum.front().second));
  }
  return fmt::format("| {}{} | {}{} | {} | {} | {} |{} {}/{} |{}{}\n", key_text(t, v.r, " | "), t.multi_cell ? " | " + v.r.cell_label : "",
                     pm(v.head), t.has_reference ? " | " + thesis_text(row.thesis) : "", params.empty() ? "—" : params,
                     v.tagp.n ? pm(v.tagp) : "—", v.heldout.n ? pm(v.heldout) : "—", transfer, v.head.n_failed, v.r.n_trials, imp_md,
                     best_md);
}

}  // namespace

std::string table_markdown(const TableModel& t) {
  const TableSpec& spec = t.spec;
  std::string md = fmt::format("# {}\n\n", spec.title);
  if (t.own)
    md += fmt::format(
        "Metric: `{}` ({}), per-trial optimum mean ± sd over trials; TAGP = one global parameter set for all "
        "trials{}.\n\n",
        t.metric, t.larger_is_better ? "larger is better" : "smaller is better",
        t.split == "half"  ? "; held out: tuned on the first half of the trials, scored on the second"
        : t.split == "loo" ? "; held out: leave one trial out"
                           : "");
  else
    md += fmt::format(
        "Metric: `{}`, mean ± sd over trials at each trial's `{}` optimum (its parameters); TAGP, held-out and "
        "transfer scores are `{}`'s and not shown.\n\n",
        t.headline, t.metric, t.metric);
  md += "| " + fmt::format("{}", fmt::join(t.key_columns, " | ")) + (t.multi_cell ? " | cell" : "") +
        (t.has_reference ? " | ours | thesis" : " | ours") + " | optimal parameters | TAGP | held out |" +
        (t.any_transfer ? " transfer (synthetic TAGP) |" : "") + " failed/total |" +
        (t.any_improvement ? " improvement % (worse/paired) |" : "") + (spec.best_variant ? " our best variant |" : "") + "\n|";
  const std::size_t columns = t.key_columns.size() + (t.multi_cell ? 1 : 0) + (t.has_reference ? 6 : 5) + (t.any_transfer ? 1 : 0) +
                              (t.any_improvement ? 1 : 0) + (spec.best_variant ? 1 : 0);
  for (std::size_t i = 0; i < columns; ++i) md += "---|";
  md += "\n";
  for (const auto& row : t.rows) md += md_row(t, row);
  if (t.any_improvement) md += improvement_block(t);
  md += uncertainty_block(t) + ranks_text(t);
  md += fmt::format("\nSource: `{}` ({} trials per cell, master seed {}); run {}, config hash {}.", t.source_path, t.trials, t.master_seed,
                    t.run_id, t.config_hash);
  if (!spec.recordings.empty())
    md += fmt::format(" This table: the run's recordings {}, summarised on their own (TAGP and held out among them).",
                      fmt::join(spec.recordings, ", "));
  if (t.source_kind == "synth")
    md += " Signals from the imubench synthesizer — a RECONSTRUCTION: the thesis's generator was never published.";
  if (!t.added_rows.empty())
    md += fmt::format(" Row{} {} added by `imubench run --with` on the base run's work items (the same signals and seeds).",
                      t.added_rows.size() > 1 ? "s" : "", fmt::join(t.added_rows, ", "));
  if (t.vs_thesis)
    md += fmt::format(" Ranking against the thesis: Kendall τ-b = {:.3f} between our means and the thesis's over the {} rows with both.",
                      t.vs_thesis->tau_b, t.vs_thesis->rows);
  if (!spec.footnote.empty()) md += "\n\n" + spec.footnote;
  if (!t.poor_coverage.empty()) {
    md +=
        "\n\nwarning{poor_coverage} (coverage check with the needed calib_coverage run's thresholds; the fit still ran), work items per "
        "row:";
    for (const auto& [label, items] : t.poor_coverage) md += fmt::format(" {} {};", label, items);
  }
  return md + "\n";
}

std::string table_tex(const TableModel& t) {
  std::string tex = "\\begin{tabular}{l" + std::string(t.key_columns.size() + (t.multi_cell ? 1 : 0), 'l') +
                    (t.any_improvement ? "llllllllll" : "lllllllll") + "}\n\\hline\n";
  tex += tex_escape(fmt::format("{}", fmt::join(t.key_columns, " & "))) + (t.multi_cell ? " & cell" : "") +
         " & ours & 95 \\% CI & median [IQR] & thesis & TAGP & failed/total & $\\Delta$ vs best [95 \\% CI] & $p$ (Holm) & vs best" +
         (t.any_improvement ? " & improvement \\%" : "") + " \\\\\n\\hline\n";
  for (const auto& row : t.rows) {
    const RowView v(row, t);
    std::string imp;
    if (t.any_improvement)
      imp = row.improvement
                ? " & " + tex_escape(fmt::format("{} vs {}", improvement_pm(*row.improvement), row.improvement->baseline->label))
                : " & --";
    const RowUncertainty& u = row.uncertainty;
    const bool paired = u.best != nullptr && u.best != row.summary;
    tex += tex_escape(key_text(t, v.r, " | ")) + (t.multi_cell ? " & " + tex_escape(v.r.cell_label) : "") + " & " + pm(v.head) + " & " +
           (std::isfinite(u.ci.lo) ? interval_text(u.ci) : "--") + " & " +
           (std::isfinite(u.spread.median) ? median_iqr_text(u.spread) : "--") + " & " + thesis_text(row.thesis) + " & " +
           (v.tagp.n ? pm(v.tagp) : "--") +
           fmt::format(" & {}/{} & {} & {} & {}{} \\\\\n", v.head.n_failed, v.r.n_trials, diff_text(u, paired, "--"),
                       paired ? p_text(u.p_holm) : "--", u.mark.empty() ? "--" : u.mark, imp);
  }
  return tex + "\\hline\n\\end{tabular}\n";
}

std::string publish_line(const std::string& file, const std::string& publish) { return csv_line({file, publish}); }

namespace {

/// STEM_ranks.csv: one line per ranked row of each block, the block's test beside it.
std::string ranks_csv(const TableModel& t) {
  std::vector<std::string> header = t.key_columns;
  header.insert(header.end(), {"cell", "label", "average_rank", "trials", "methods", "friedman_chi2", "friedman_p", "nemenyi_q_alpha",
                               "nemenyi_cd", "alpha"});
  std::string csv = csv_line(header);
  for (const RankBlock& b : t.ranks) {
    const stats::Friedman& f = b.friedman;
    for (std::size_t k = 0; k < b.rows.size(); ++k) {
      const RowSummary& r = *t.rows[b.rows[k]].summary;
      std::vector<std::string> line;
      for (std::size_t c = 0; c < t.key_columns.size(); ++c) line.push_back(c < r.key.size() ? r.key[c] : "");
      line.insert(line.end(), {b.cell_label, r.label, fmt_num(f.average_rank[k]), std::to_string(f.blocks), std::to_string(f.methods),
                               fmt_num(f.chi2), fmt_num(f.p), fmt_num(f.q_alpha), fmt_num(f.cd), fmt_num(kStatsAlpha)});
      csv += csv_line(line);
    }
  }
  return csv;
}

/// STEM_kendall.csv: Kendall's τ-b between our means and the thesis's.
std::string kendall_csv(const TableModel& t) {
  return csv_line({"rows", "kendall_tau_b"}) + csv_line({std::to_string(t.vs_thesis->rows), fmt_num(t.vs_thesis->tau_b)});
}

}  // namespace

void write_tables(const fs::path& dir, const std::vector<TableModel>& tables) {
  std::string pub = publish_line("file", "publish");
  for (const auto& t : tables) {
    const fs::path base = dir / "tables" / t.spec.stem;
    std::vector<std::pair<std::string, std::string>> files{{".csv", table_csv(t)}, {".md", table_markdown(t)}, {".tex", table_tex(t)}};
    if (!t.ranks.empty()) files.emplace_back("_ranks.csv", ranks_csv(t));
    if (t.vs_thesis) files.emplace_back("_kendall.csv", kendall_csv(t));
    for (const auto& [ext, text] : files) {
      write_file_atomic(base.string() + ext, text);
      pub += publish_line(t.spec.stem + ext, t.spec.publish);
    }
  }
  write_file_atomic(dir / "tables" / "publish.csv", pub);
}

}  // namespace imubench::engine
