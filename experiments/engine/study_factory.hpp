// The three studies, one file each; make_study (study.cpp) picks by the config's `study`.
#pragma once

#include "experiments/engine/study.hpp"

namespace imubench::engine {

std::unique_ptr<Study> make_orientation_study(const ExperimentConfig& cfg);
std::unique_ptr<Study> make_detection_study(const ExperimentConfig& cfg, const NeededRuns& needs);
std::unique_ptr<Study> make_calibration_study(const ExperimentConfig& cfg, const NeededRuns& needs);
/// The calibration study with metric.name = "coverage_roc": the coverage check's ROC (docs/studies/calibration.md).
std::unique_ptr<Study> make_coverage_study(const ExperimentConfig& cfg);

}  // namespace imubench::engine
