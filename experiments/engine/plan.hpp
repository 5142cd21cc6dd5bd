// A run's plan: everything decided once before the first work item (docs/architecture.md, "A run's
// stages"): the validated config (never changed afterwards), the workspace, the runs it needs, the
// study, the source, the headline metric and each tuned row's search space.
//
//   config  →  plan  →  work items (execute.hpp)  →  summary (summary.hpp)  →  table models  →  csv / md / tex
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "experiments/engine/config.hpp"
#include "experiments/engine/source.hpp"
#include "experiments/engine/study.hpp"
#include "experiments/workspace/workspace.hpp"

namespace imubench::engine {

/// How a continuous tuner searches one row's tuned parameters.
struct TunerSpace {
  std::vector<bool> log10;             ///< per tuned parameter: searched in log10 of it (tuners.hpp log10_space)
  std::vector<bool> integer;           ///< per tuned parameter: rounded at every evaluation
  std::vector<double> fallback_start;  ///< per tuned parameter: its default (mid-bounds when it has none)
};

struct Plan {
  Plan() = default;
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;

  ExperimentConfig cfg;  ///< as validated; nothing below changes it
  Workspace workspace;
  std::string metric;              ///< the headline metric: the config's, else the study's default
  bool maximize = false;           ///< larger is better for it
  std::size_t trials = 0;          ///< per source cell (a dataset: its recordings)
  std::size_t items = 0;           ///< work items: cells × trials
  NeededRuns needs;                ///< the runs named by `needs`, each a finished run folder
  std::vector<TunerSpace> spaces;  ///< per algorithm entry (empty for grid rows)
  std::unique_ptr<Source> source;
  std::unique_ptr<Study> study;
};

/// Builds the plan of a validated config: resolves its needed runs in the workspace (each must be a
/// finished run of the config of that name), the study, the source (every cell validated), the
/// metric and the tuners' spaces. Throws ConfigError naming the config key. The study and the
/// source refer to plan->cfg, so a plan stays where it was built.
std::unique_ptr<const Plan> make_plan(ExperimentConfig cfg, const Workspace& ws);
/// Runs the study's stages registered at `at`, in order (run_dir: the run folder).
void run_stages(const Plan& plan, StudyStage::At at, const std::filesystem::path& run_dir);

}  // namespace imubench::engine
