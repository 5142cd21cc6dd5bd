// A study turns (source item, algorithm, parameter set) into metric values; the runner and the
// summary are the same for the three studies. Metrics are computed apart from tables (evo/BROAD style).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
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

struct Plan;

/// The runs a config needs (`needs = [...]`): config name -> its finished run folder.
using NeededRuns = std::map<std::string, std::filesystem::path>;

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

class Study;

/// A study-specific pass of a run at one point of the pipeline (run, report and merge call a
/// study's stages in order): before the work items (detection: the common thresholds; coverage:
/// the reference fits of the real bases) or after the tables (coverage: its ROC and thresholds).
/// Stages before the items are deterministic, so every process and shard repeats them.
struct StudyStage {
  enum class At { before_items, after_tables };
  At at;
  std::string name;
  std::function<void(const Plan& plan, const std::filesystem::path& run_dir)> run;
};

class Study {
 public:
  virtual ~Study() = default;
  /// The study-specific passes (none by default).
  virtual std::vector<StudyStage> stages() { return {}; }
  /// Metrics the TAGP reports beside the headline one (detection: correlation).
  virtual std::vector<std::string> tagp_also() const { return {}; }
  virtual std::string default_metric() const = 0;
  /// Whether larger is better for this metric.
  virtual bool maximize(const std::string& metric) const = 0;
  /// The algorithm family this study evaluates.
  virtual Family family() const = 0;
  /// Checks that an algorithm belongs to this study's family (throws ConfigError naming the entry).
  void check(const AlgorithmEntry& entry) const;
  /// Common thresholds of (algorithm index, grid cell) after the stages before the items (detection), else empty.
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
  /// The evaluations of one lane batch of grid points (lane_batches.hpp), in order, each with the
  /// numbers of evaluate() on its point. Default: evaluate() each; the orientation study runs the
  /// filter's parameter lanes (OrientationFilter::run_lanes).
  virtual std::vector<Evaluation> evaluate_lanes(const SourceItem& item, std::size_t algorithm, const AlgorithmEntry& entry,
                                                 const std::vector<ParamSet>& params) const {
    std::vector<Evaluation> out;
    for (const ParamSet& ps : params) out.push_back(evaluate(item, algorithm, entry, ps));
    return out;
  }
  /// Refines a chosen grid `point` of `algorithm` (detection fsd/ltsd: the ±2, ±1, ±0.5 dB
  /// threshold search of docs/studies/detection.md#threshold-refinement-fsd-ltsd): the refinement is chosen by the mean headline metric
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
};

/// "orientation", "detection", "calibration"; the config's [metric] table is validated here, and a
/// study reads what it consumes of the needed runs (detection: the synthetic TAGP it transfers;
/// calibration: the coverage thresholds).
std::unique_ptr<Study> make_study(const ExperimentConfig& cfg, const NeededRuns& needs);

}  // namespace imubench::engine
