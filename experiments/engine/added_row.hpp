// `imubench run CONFIG --with NAME`: one more row for any registered algorithm in an existing config
// (a thesis config included), run on the finished work items of the config's base run — the same
// signals and seeds — so that only the new row runs and the tables rank it among the others
// (README.md#compare-your-algorithm, docs/statistics.md#add-a-row-to-any-config-imubench-run-config---with-name).
#pragma once

#include <string>
#include <vector>

#include "experiments/engine/runner.hpp"

namespace imubench::engine {

struct AddedRow {
  std::string name;                 ///< registry name
  std::string label;                ///< row label (default: the name)
  std::vector<std::string> params;  ///< "k=v" fixed parameters
  /// "k=v1,v2,..." values, or "k=linspace:a:b:n", "k=logspace:a:b:n" (decades), "k=range:a:b:step"
  std::vector<std::string> grid;
  std::string tuner;              ///< a continuous tuner (empty: the grid only)
  std::vector<std::string> tune;  ///< "k=lo:hi": a tuned parameter and its bounds (or "k" for its range)
  std::string base;               ///< the base run folder (default: the workspace's run of the config)
};

/// The config's text with the row appended as an [[algorithm]] with in_every_table = true (the
/// config's own lines keep their numbers). Throws std::invalid_argument naming the flag.
std::string config_with_row(const std::string& config_text, const AddedRow& row, const std::string& base_note);

/// Checks that the base run ran this config's text with the same quick flag and trial count and
/// is complete, then runs the added row alone on each of its work items into options.out (default:
/// the base folder + "_with_LABEL") and renders summary and tables. Returns the output folder.
std::string run_with_row(const std::string& config_path, const AddedRow& row, RunOptions options);

}  // namespace imubench::engine
