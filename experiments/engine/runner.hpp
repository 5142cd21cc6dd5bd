// The experiment runner: config -> plan (plan.hpp) -> the study's stages before the items -> OpenMP
// over (source cell × trial) work items (execute.hpp), one fragment per item (items/NNNNNN.csv,
// counts/NNNNNN.bin, written atomically) -> trials.csv in item order -> summary -> table models ->
// csv/md/tex -> the study's stages after the tables. Results are identical byte for byte for any
// thread count and sharding. Paths come from the process's workspace (Workspace::current()).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/engine/config.hpp"

namespace imubench::engine {

struct RunOptions {
  std::string out;                      ///< output folder (default: the workspace's runs/NAME)
  int threads = 0;                      ///< 0: OpenMP default
  std::optional<std::size_t> trials;    ///< override the config's trial count
  std::size_t shard_k = 1, shard_n = 1; ///< run work items i with (i mod N) + 1 == k
  bool resume = false;                  ///< skip work items whose fragment exists
  bool quick = false;                   ///< apply the config's [quick] overrides
  bool quiet = false;
  std::string progress = "auto";        ///< auto (a terminal line when stderr is a tty) | plain | none
  /// `run --with` (added_row.hpp): the config's text with the added row, run instead of the file's,
  /// and a finished run of the same work items whose rows are kept: only entries from `reuse_from_entry` run.
  std::string config_text, reuse_items;
  std::size_t reuse_from_entry = 0;
};

/// Runs a config; returns the output folder. Throws ConfigError / std::runtime_error.
std::string run_experiment(const std::string& config_path, const RunOptions& options);
/// Combines shard folders into exactly what one process would have written.
void merge_runs(const std::vector<std::string>& dirs, const std::string& out);
/// Re-renders summary and tables from a finished run folder.
void report_run(const std::string& dir);
/// The config a run folder ran, validated as it was (its manifest's quick flag and trial count).
ExperimentConfig config_of_run(const std::filesystem::path& dir);

}  // namespace imubench::engine
