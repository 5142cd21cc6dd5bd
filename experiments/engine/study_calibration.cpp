// Calibration study (spec-calibration §7). PARTIAL: the leave-one-set-out protocol over the
// synthesizer's calibration sets is scored by the mean norm error of the held-out sets' static
// poses; the thesis's element-error tables (T1–T3 exact scoring) are not wired yet.
#include <cmath>

#include "algorithms/registry.hpp"
#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

namespace {

class CalibrationStudy final : public Study {
 public:
  explicit CalibrationStudy(const ExperimentConfig& cfg) {
    metric_ = cfg.metric.empty() ? default_metric() : cfg.metric;
  }
  std::string default_metric() const override { return "heldout_norm_error"; }
  bool maximize(const std::string&) const override { return false; }
  void check(const AlgorithmEntry& e) const override {
    const AlgorithmInfo* info = find_algorithm(e.name);
    if (info == nullptr || info->family != Family::calibrator)
      throw ConfigError(e.where + "algorithm '" + e.name + "' is not a calibrator (known: " + algorithm_names(Family::calibrator) + ")");
  }
  Evaluation evaluate(const SourceItem&, std::size_t, const AlgorithmEntry&, const ParamSet&) const override {
    Evaluation ev;
    ev.status = Status::failed("not_implemented", "the calibration study scoring is not wired into the engine yet");
    ev.metrics.push_back({metric_, NAN});
    return ev;
  }

 private:
  std::string metric_;
};

}  // namespace

std::unique_ptr<Study> make_calibration_study(const ExperimentConfig& cfg) { return std::make_unique<CalibrationStudy>(cfg); }

}  // namespace imubench::engine
