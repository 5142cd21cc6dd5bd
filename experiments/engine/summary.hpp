// From trials.csv (and the counts sidecars) to summary.csv and the tables: per-trial optimum
// (mean ± sd of the metric and of the optimal parameters, the thesis's "oracle" numbers), the
// single trial-agnostic global parameter set (TAGP), and held-out scores when trials are split.
#pragma once

#include <filesystem>

#include "experiments/engine/config.hpp"
#include "experiments/engine/source.hpp"
#include "experiments/engine/study.hpp"

namespace imubench::engine {

/// `source` (when given) lets the study refine a TAGP with another pass over the items
/// (Study::refine_global); without it the TAGP is the grid's.
void write_summary_and_tables(const std::filesystem::path& run_dir, const ExperimentConfig& cfg, const Study& study,
                              const Source* source = nullptr);

}  // namespace imubench::engine
