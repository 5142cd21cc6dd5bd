// From trials.csv (and the counts sidecars) to summary.csv and the tables: per-trial optimum
// (mean ± sd of the metric and of the optimal parameters, the thesis's "oracle" numbers), the
// single trial-agnostic global parameter set (TAGP), and held-out scores when trials are split.
#pragma once

#include <filesystem>

#include "experiments/engine/config.hpp"
#include "experiments/engine/study.hpp"

namespace imubench::engine {

void write_summary_and_tables(const std::filesystem::path& run_dir, const ExperimentConfig& cfg, const Study& study);

}  // namespace imubench::engine
