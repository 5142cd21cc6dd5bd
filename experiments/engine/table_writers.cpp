#include "experiments/engine/table_writers.hpp"

#include <fmt/format.h>

#include "experiments/engine/files.hpp"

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
  for (const auto& q : t.quantities) header.insert(header.end(), {strip(q) + "_mean", strip(q) + "_sd"});
  header.insert(header.end(), {"tagp_mean", "tagp_sd", "tagp_params", "heldout_mean", "heldout_sd"});
  if (t.any_transfer) header.insert(header.end(), {"transfer_mean", "transfer_sd", "transfer_corr_mean", "transfer_params"});
  header.insert(header.end(), {"n_trials", "n_failed", "thesis_mean", "thesis_sd"});
  if (t.spec.best_variant) header.insert(header.end(), {"best_variant", "best_variant_mean", "best_variant_sd"});
  if (t.any_improvement)
    header.insert(header.end(), {"improvement_vs", "improvement_pct_mean", "improvement_pct_sd", "n_worse", "thesis_means_improvement_pct"});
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
      f.insert(f.end(), {if_n(v.transfer, v.transfer.mean), if_n(v.transfer, v.transfer.sd),
                         if_n(v.transfer_corr, v.transfer_corr.mean), v.r.transfer_params});
    f.insert(f.end(), {std::to_string(v.r.n_trials), std::to_string(v.head.n_failed), row.thesis.mean, row.thesis.sd});
    if (t.spec.best_variant) {
      const RowSummary& b = *row.best_variant;
      const Stat& bs = b.optimum.front().second;
      f.insert(f.end(), {b.key.size() > 1 ? b.key[1] : "", fmt_num(bs.mean), fmt_num(bs.sd)});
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
  std::string out = "\nGating gain as the paper prints it: per trial 100 (m − m_G) / m of the two rows' per-trial optima, mean ± sd "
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
    md += fmt::format("Metric: `{}` ({}), per-trial optimum mean ± sd over trials; TAGP = one global parameter set for all "
                      "trials{}.\n\n",
                      t.metric, t.larger_is_better ? "larger is better" : "smaller is better",
                      t.split == "half"  ? "; held out: tuned on the first half of the trials, scored on the second"
                      : t.split == "loo" ? "; held out: leave one trial out"
                                         : "");
  else
    md += fmt::format("Metric: `{}`, mean ± sd over trials at each trial's `{}` optimum (its parameters); TAGP, held-out and "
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
  md += fmt::format("\nSource: `{}` ({} trials per cell, master seed {}); run {}, config hash {}.", t.source_path, t.trials, t.master_seed,
                    t.run_id, t.config_hash);
  if (!spec.recordings.empty())
    md += fmt::format(" This table: the run's recordings {}, summarised on their own (TAGP and held out among them).",
                      fmt::join(spec.recordings, ", "));
  if (t.source_kind == "synth")
    md += " Signals from the imubench synthesizer — a RECONSTRUCTION: the thesis's generator was never published.";
  if (!spec.footnote.empty()) md += "\n\n" + spec.footnote;
  if (!t.poor_coverage.empty()) {
    md += "\n\nwarning{poor_coverage} (coverage check with the needed calib_coverage run's thresholds; the fit still ran), work items per row:";
    for (const auto& [label, items] : t.poor_coverage) md += fmt::format(" {} {};", label, items);
  }
  return md + "\n";
}

std::string table_tex(const TableModel& t) {
  std::string tex = "\\begin{tabular}{l" + std::string(t.key_columns.size() + (t.multi_cell ? 1 : 0), 'l') +
                    (t.any_improvement ? "lllll" : "llll") + "}\n\\hline\n";
  tex += tex_escape(fmt::format("{}", fmt::join(t.key_columns, " & "))) + (t.multi_cell ? " & cell" : "") + " & ours & thesis & TAGP & failed/total" +
         (t.any_improvement ? " & improvement \\%" : "") + " \\\\\n\\hline\n";
  for (const auto& row : t.rows) {
    const RowView v(row, t);
    std::string imp;
    if (t.any_improvement)
      imp = row.improvement ? " & " + tex_escape(fmt::format("{} vs {}", improvement_pm(*row.improvement), row.improvement->baseline->label))
                            : " & --";
    tex += tex_escape(key_text(t, v.r, " | ")) + (t.multi_cell ? " & " + tex_escape(v.r.cell_label) : "") + " & " + pm(v.head) + " & " +
           thesis_text(row.thesis) + " & " + (v.tagp.n ? pm(v.tagp) : "--") + fmt::format(" & {}/{}{} \\\\\n", v.head.n_failed, v.r.n_trials, imp);
  }
  return tex + "\\hline\n\\end{tabular}\n";
}

std::string publish_line(const std::string& file, const std::string& publish) { return csv_line({file, publish}); }

void write_tables(const fs::path& dir, const std::vector<TableModel>& tables) {
  std::string pub = publish_line("file", "publish");
  for (const auto& t : tables) {
    write_file_atomic(dir / "tables" / (t.spec.stem + ".csv"), table_csv(t));
    write_file_atomic(dir / "tables" / (t.spec.stem + ".md"), table_markdown(t));
    write_file_atomic(dir / "tables" / (t.spec.stem + ".tex"), table_tex(t));
    for (const char* ext : {".md", ".csv", ".tex"}) pub += publish_line(t.spec.stem + ext, t.spec.publish);
  }
  write_file_atomic(dir / "tables" / "publish.csv", pub);
}

}  // namespace imubench::engine
