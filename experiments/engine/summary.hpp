// From trials.csv (and the counts sidecars) to the rows of summary.csv and the tables: per-trial
// optimum (mean ± sd of the metric and of the optimal parameters, the thesis's "oracle" numbers),
// the single trial-agnostic global parameter set (TAGP, refined by the study where it refines), and
// held-out scores when trials are split (docs/results-format.md).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/engine/table_model.hpp"

namespace imubench::engine {

struct Plan;

struct Summary {
  std::vector<RowSummary> rows;                      ///< per (source cell, algorithm entry)
  std::map<std::string, std::size_t> poor_coverage;  ///< work items whose coverage check warned, per label
  /// The rows of the tables that summarise a subset of the recordings (TableSpec::recordings), by stem.
  std::map<std::string, std::vector<RowSummary>> table_rows;
};

/// Reads a run folder's trials.csv and counts/ (the run must be complete). With refine = false the
/// TAGP and held-out points stay the grid's (Study::refine_global is not asked; tests compare); with
/// global = false there are none, only the per-trial optimum (`imubench compare`: no study stage
/// needs to run first).
Summary summarise(const Plan& plan, const std::filesystem::path& run_dir, bool refine = true, bool global = true);
void write_summary_csv(const std::filesystem::path& run_dir, const Summary& summary);

}  // namespace imubench::engine
