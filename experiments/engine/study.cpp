#include "experiments/engine/study.hpp"

#include <cmath>

#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

double metric_value(const std::vector<MetricValue>& metrics, const std::string& name) {
  for (const auto& m : metrics)
    if (m.name == name) return m.value;
  return NAN;
}

double Evaluation::value(const std::string& name) const { return metric_value(metrics, name); }

void Study::check(const AlgorithmEntry& e) const {
  const AlgorithmInfo* info = find_algorithm(e.name);
  if (info == nullptr || info->family != family())
    throw ConfigError(e.where + "algorithm '" + e.name + "' is not a " + family_name(family()) + " (known: " +
                      algorithm_names(family()) + ")");
}

std::unique_ptr<Study> make_study(const ExperimentConfig& cfg, const NeededRuns& needs) {
  std::unique_ptr<Study> s;
  if (cfg.study == "orientation") s = make_orientation_study(cfg);
  else if (cfg.study == "detection")
    s = make_detection_study(cfg, needs);
  else if (const auto* n = cfg.metric_options.get("name"); n && n->value<std::string>() == "coverage_roc")
    s = make_coverage_study(cfg);
  else
    s = make_calibration_study(cfg, needs);
  for (const auto& e : cfg.algorithms) s->check(e);
  return s;
}

}  // namespace imubench::engine
