// `imubench compare RUN_A RUN_B`: the rows two runs have in common (same source cell and label),
// paired over the work items both ran on the same signal (same cell, recording and data seed): per
// row the difference B − A of the per-trial optimum with its 95 % interval and the Wilcoxon p-value,
// Holm-adjusted over the rows (table_stats.hpp, docs/statistics.md).
#pragma once

#include <string>
#include <vector>

#include "experiments/engine/table_model.hpp"

namespace imubench::engine {

struct ComparedRow {
  std::string cell_label, label;
  double mean_a = NAN, mean_b = NAN;  ///< over the paired items
  PairedDifference diff;              ///< B − A
  double p_holm = NAN;
};

struct Comparison {
  std::string run_a, run_b, id_a, id_b, metric;
  bool larger_is_better = false;
  std::size_t items_a = 0, items_b = 0, items_paired = 0;
  std::vector<ComparedRow> rows;
};

/// Compares two finished run folders on `metric` (empty: the runs' headline metric). Throws
/// std::runtime_error when they share no work item, no row, or the metric is not theirs.
Comparison compare_runs(const std::string& run_a, const std::string& run_b, const std::string& metric);
std::string comparison_markdown(const Comparison& c);
std::string comparison_json(const Comparison& c);

}  // namespace imubench::engine
