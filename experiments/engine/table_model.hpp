// A table as data, apart from how it is written: which rows a [[table]] shows, each row's numbers
// beside the thesis's, the detection tables' best variants and INMED 2014's gating gains.
// table_writers.cpp renders one model as csv, md and tex; nothing here formats a number.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/statistics.hpp"

namespace imubench::engine {

struct Stat {
  double mean = NAN, sd = NAN;
  std::size_t n = 0, n_failed = 0;
};

/// The summary of one (source cell, algorithm entry).
struct RowSummary {
  std::string label, algorithm, tuner, cell_label;
  std::vector<std::string> key, reference_key;
  std::size_t cell = 0, n_trials = 0;
  std::vector<std::pair<std::string, Stat>> optimum;  ///< headline metric first, then metrics, then "param:NAME"
  std::vector<std::pair<std::string, Stat>> tagp, heldout;
  std::map<std::size_t, double> optimum_by_item;  ///< headline metric at each work item's optimum (NaN: failed)
  /// Every other metric of the optimum at each work item (a table's `metric` pairs its rows by them).
  std::map<std::string, std::map<std::size_t, double>> metric_by_item;
  std::map<std::string, double> tagp_params;
  std::vector<std::pair<std::string, Stat>> transfer;  ///< detection: the synthetic TAGP on this set
  std::string transfer_params;
};

/// The thesis's published number of a row ("" where the reference table has none).
struct Published {
  std::string mean, sd;
};

/// A row's per-trial gain over its baseline, paired by work item: 100 (m_base − m_row) / m_base
/// (sign flipped when larger is better), so a positive value means the row is better.
struct Improvement {
  const RowSummary* baseline = nullptr;
  Stat pct;
  std::size_t worse = 0, paired = 0;
  Published baseline_thesis;  ///< the baseline's published number
  std::string published;      ///< the same gain from the two published means ("" without them)
};

/// A paired comparison of two rows over the work items where both have a value (table_stats.hpp).
struct PairedDifference {
  std::size_t paired = 0;
  double mean = NAN;       ///< mean of (row − reference) over the paired items
  stats::Interval ci;      ///< its 95 % BCa bootstrap interval
  stats::SignedRank test;  ///< two-sided Wilcoxon signed-rank test of the differences
};

/// A row's uncertainty: over its own trials, and paired with the best row of its block (cell).
struct RowUncertainty {
  stats::Interval ci;                ///< 95 % BCa bootstrap interval of the mean over trials
  stats::Spread spread;              ///< median and quartiles over trials
  const RowSummary* best = nullptr;  ///< the block's best row (by mean); this row's own summary when it is the best
  PairedDifference vs_best;          ///< empty for the best row itself
  double p_holm = NAN;               ///< vs_best's p, Holm-adjusted over the block's other rows
  /// "best"; "tied" when the adjusted p is at least 0.05 (not distinguishable from the best);
  /// "distinct"; "" when the row or the pairing has no value.
  std::string mark;
};

struct TableRow {
  const RowSummary* summary = nullptr;
  Stat head;  ///< the shown headline: the run metric's per-trial optimum, or the table's `metric` there
  RowUncertainty uncertainty;
  Published thesis;
  std::optional<Improvement> improvement;    ///< tables with `improvement`: this row's, when it has a baseline
  const RowSummary* best_variant = nullptr;  ///< tables with `best_variant`: the proposal's best row
};

/// Ranks of one block of rows (a source cell) over the trials every one of them has: Friedman's
/// test, the average ranks and Nemenyi's critical difference (tables with >= 3 rows on >= 5 trials).
struct RankBlock {
  std::string cell_label;
  std::vector<std::size_t> rows;  ///< indices into TableModel::rows, in table order
  stats::Friedman friedman;       ///< average_rank in the order of `rows`
};

/// Kendall's τ-b between our means and the thesis's over the rows that have both.
struct RankAgreement {
  std::size_t rows = 0;
  double tau_b = NAN;
};

struct TableModel {
  TableSpec spec;
  std::vector<std::string> key_columns;  ///< the reference table's key columns (default "algorithm")
  std::vector<std::string> quantities;   ///< the optimum's further quantities, in first-seen order
  std::vector<TableRow> rows;
  std::string metric;    ///< the run's headline metric (TAGP, held out and transfer are its)
  std::string headline;  ///< the quantity shown as "ours": the table's `metric`, else the run's
  bool own = true;       ///< headline == metric: the thesis's numbers, TAGP, held out and transfer apply
  bool larger_is_better = false;
  bool has_reference = false;
  bool multi_cell = false;    ///< every source cell shown, one block each
  bool any_transfer = false;  ///< some row carries the synthetic TAGP's transfer
  bool any_improvement = false;
  /// The INMED 2014 block: (row, baseline) pairs in columns, further rows sharing a baseline below.
  std::vector<const TableRow*> improvement_columns, improvement_below;
  std::vector<RankBlock> ranks;            ///< blocks that qualify for the rank analysis
  std::optional<RankAgreement> vs_thesis;  ///< tables beside a reference with >= 2 rows having both numbers
  /// Footnote material.
  std::string split, source_path, run_id, config_hash, source_kind;
  std::size_t trials = 0;
  std::uint64_t master_seed = 0;
  std::map<std::string, std::size_t> poor_coverage;  ///< calibration: work items the coverage check warned about, per label
  std::vector<std::string> added_rows;               ///< labels of the rows `imubench run --with` added (AlgorithmEntry::in_every_table)
};

struct TableInputs {
  const ExperimentConfig* cfg = nullptr;
  std::string metric;
  std::size_t trials = 0;
  bool larger_is_better = false;
  std::string run_id;
  std::filesystem::path reference_dir;  ///< STEM.csv of the thesis's published tables
  std::map<std::string, std::size_t> poor_coverage;
};

/// The model of every table of a run (the config's [[table]]s, or one table of every row); a table
/// over a subset of the recordings takes its rows from `subsets` (by stem). Throws
/// std::runtime_error when a table's `metric` is not a metric of the run.
std::vector<TableModel> build_tables(const TableInputs& in, const std::vector<RowSummary>& rows,
                                     const std::map<std::string, std::vector<RowSummary>>& subsets = {});

}  // namespace imubench::engine
