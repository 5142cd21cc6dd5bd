// A study turns (source item, algorithm, parameter set) into metric values; the runner and the
// summary are the same for the three studies. Metrics are computed apart from tables (evo/BROAD style).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "algorithms/core/detector.hpp"
#include "algorithms/core/status.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/source.hpp"

namespace imubench::engine {

struct MetricValue {
  std::string name;
  double value;
};
/// The value of metric `name` in `metrics`; NaN when absent.
double metric_value(const std::vector<MetricValue>& metrics, const std::string& name);

struct Evaluation {
  std::vector<MetricValue> metrics;  ///< the headline metric first; optimal inner parameters (e.g. threshold) too
  Status status;
  std::vector<double> residuals;     ///< per-sample errors (for the residual tuners), may be empty
  std::vector<Confusion> counts;     ///< detection: confusion counts at the common thresholds
  double value(const std::string& name) const;  ///< NaN when absent
};

/// An evaluation outside the grid, written after an (item, algorithm)'s grid rows under its own
/// stage name (detection: "transfer", the synthetic TAGP applied to a real set).
struct ExtraEvaluation {
  std::string stage;
  ParamSet params;
  Evaluation ev;
};

/// A global (TAGP) point refined after the summary chose it: its parameters and the metrics of
/// each item (in the order asked for) at it.
struct RefinedPoint {
  ParamSet params;
  std::vector<std::vector<MetricValue>> metrics;
};

class Study {
 public:
  virtual ~Study() = default;
  virtual std::string default_metric() const = 0;
  /// Whether larger is better for this metric.
  virtual bool maximize(const std::string& metric) const = 0;
  /// The algorithm family this study evaluates.
  virtual Family family() const = 0;
  /// Checks that an algorithm belongs to this study's family (throws ConfigError naming the entry).
  void check(const AlgorithmEntry& entry) const;
  /// Deterministic first pass every process and shard repeats (detection: common thresholds).
  virtual void prepare(const Source& /*source*/, const std::vector<AlgorithmEntry>& /*algorithms*/) {}
  /// Common thresholds of (algorithm index, grid cell) after prepare (detection), else empty.
  virtual const std::vector<double>& common_thresholds(std::size_t /*algorithm*/, std::size_t /*cell*/) const {
    static const std::vector<double> none;
    return none;
  }
  /// True when trials.csv keeps only each (item, algorithm)'s best grid row: the summary then takes
  /// TAGP and held-out from the counts sidecars (detection, where the grid rows would be ~1 GB).
  virtual bool compact_grid_rows() const { return false; }
  virtual std::vector<ExtraEvaluation> extra_evaluations(const SourceItem& /*item*/, std::size_t /*algorithm*/,
                                                         const AlgorithmEntry& /*entry*/) const {
    return {};
  }
  virtual Evaluation evaluate(const SourceItem& item, std::size_t algorithm, const AlgorithmEntry& entry,
                              const ParamSet& params) const = 0;
  /// Refines a chosen grid `point` of `algorithm` (detection fsd/ltsd: the ±2, ±1, ±0.5 dB
  /// threshold search of spec-detection §3): the refinement is chosen by the mean headline metric
  /// over the items `tune` and its metrics are returned for the items `score`, in that order (both
  /// subsets of `all`, the row's items: TAGP tunes and scores on all, held out on its split). One
  /// more pass over `all` per point, cached; nullopt when the entry has nothing to refine or the
  /// search fails.
  virtual std::optional<RefinedPoint> refine_global(const Source& /*source*/, std::size_t /*algorithm*/,
                                                    const AlgorithmEntry& /*entry*/, const ParamSet& /*point*/,
                                                    const std::vector<std::size_t>& /*all*/,
                                                    const std::vector<std::size_t>& /*tune*/,
                                                    const std::vector<std::size_t>& /*score*/) const {
    return std::nullopt;
  }
  /// After summary.csv and the tables (run, report, merge): outputs a study derives from the whole
  /// trials.csv (calibration coverage ROC: coverage_thresholds.toml and its table).
  virtual void finish(const std::filesystem::path& /*run_dir*/, const ExperimentConfig& /*cfg*/) const {}
};

/// "orientation", "detection", "calibration"; `options` is the config's [metric] table (validated here).
std::unique_ptr<Study> make_study(const ExperimentConfig& cfg);

}  // namespace imubench::engine
