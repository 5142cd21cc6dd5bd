// The ROC-tuned coverage thresholds (docs/studies/calibration.md): written by a calib_coverage run
// (OUT/coverage_thresholds.toml), read by the configs that need that run and by `imubench apply`
// (its --coverage-thresholds, default the workspace's published copy). Calibrators read no files:
// the engine and the CLI load it here and pass the buckets in CalibSession::coverage_thresholds.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "experiments/workspace/workspace.hpp"

namespace imubench::engine {

/// The published copy in a workspace: RESULTS/thesis/calib_coverage_thresholds.toml.
std::string published_coverage_thresholds_path(const Workspace& ws);
/// (N, empty-bin threshold) per bucket, sorted by N; empty when the file does not exist. A file that
/// exists but is malformed throws std::runtime_error naming it.
std::vector<std::pair<double, double>> load_coverage_thresholds(const std::string& path);

}  // namespace imubench::engine
