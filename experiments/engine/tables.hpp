// Tables rendered from the summary, each row beside the thesis's published number where one
// exists: OUT/tables/STEM.{csv,md,tex}. Numbers come only from the run.
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/engine/config.hpp"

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
  std::map<std::string, double> tagp_params;
  std::vector<std::pair<std::string, Stat>> transfer;  ///< detection: the synthetic TAGP on this set
  std::string transfer_params;
};

/// `table_rows`: the rows of the tables that summarise a subset of the recordings, by stem.
void render_tables(const std::filesystem::path& run_dir, const ExperimentConfig& cfg, const std::vector<RowSummary>& rows,
                   const std::map<std::string, std::vector<RowSummary>>& table_rows = {});
/// The reference folder (results/reference/thesis in the source tree).
std::filesystem::path reference_dir();

}  // namespace imubench::engine
