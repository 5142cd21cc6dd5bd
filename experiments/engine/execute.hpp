// One work item: every algorithm entry of the plan on one source item, in config order — its grid,
// the study's extra evaluations, then the continuous tuner from the best grid point — as the rows of
// trials.csv and the counts sidecar (docs/results-format.md).
#pragma once

#include <string>
#include <vector>

#include "experiments/engine/plan.hpp"

namespace imubench::engine {

struct ItemOutput {
  std::string rows;    ///< trials.csv rows of the item (no header)
  std::string counts;  ///< counts/NNNNNN.bin: per entry and grid cell, uint32 n then n Confusion
};

/// A parameter set as trials.csv's params column writes it: k=v;k=v in name order.
std::string params_text(const ParamSet& ps);

/// The trials.csv header.
const std::vector<std::string>& trials_header();

/// Runs the item's entries from `first_entry` on (run --with: only the added row); adds each
/// entry's wall time to `seconds` (indexed like plan.cfg.algorithms).
ItemOutput run_item(const Plan& plan, const SourceItem& item, std::vector<double>& seconds, std::size_t first_entry = 0);

}  // namespace imubench::engine
