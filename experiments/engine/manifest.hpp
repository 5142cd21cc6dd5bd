// manifest.json: what produced a run (git sha, compiler, flags, dependency versions, threads, wall time, peak memory).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace imubench::engine {

struct Plan;

/// Where a run's time went: the study's preparation (wall) and each algorithm entry's summed
/// thread time over the work items run now (labels in config order; repeated labels are summed).
struct RunTimes {
  double prepare_s = 0.0;
  std::vector<std::pair<std::string, double>> algorithm_s;
};

void write_manifest(const std::filesystem::path& out, const Plan& plan, const std::string& config_path, std::size_t items_run,
                    std::size_t shard_k, std::size_t shard_n, double wall_s, const RunTimes& times = {});
/// The process's peak resident memory so far (MiB): a run's peak when written at its end.
double peak_rss_mib();
/// The short hash of a run's manifest identity (config hash + git sha), for table footnotes.
std::string manifest_id(const std::filesystem::path& run_dir);
/// `git rev-parse HEAD` of a folder (the workspace's root), or "unknown".
std::string git_sha(const std::filesystem::path& dir);

}  // namespace imubench::engine
