// The committed ROC-tuned coverage thresholds (spec-calibration §6): an input file written by the
// calib_coverage run (OUT/coverage_thresholds.toml) and copied by scripts/reproduce.sh to
// experiments/coverage_thresholds.toml. Calibrators read no files: the engine and the CLI load it
// here and pass the buckets in CalibSession::coverage_thresholds.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace imubench::engine {

/// experiments/coverage_thresholds.toml in the source tree.
std::string default_coverage_thresholds_path();
/// (N, empty-bin threshold) per bucket, sorted by N; empty when the file does not exist. A file that
/// exists but is malformed throws std::runtime_error naming it.
std::vector<std::pair<double, double>> load_coverage_thresholds(const std::string& path);

}  // namespace imubench::engine
