// Motion-intensity / rest detectors (docs/studies/detection.md#common-conventions): a continuous
// score per sample, active = score > threshold (1 = activity / intense motion, 0 = rest / smooth).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/params.hpp"
#include "algorithms/core/types.hpp"

namespace imubench {

struct DetectorOutput {
  std::vector<double> score;
  std::vector<std::uint8_t> active;
};

/// Confusion counts against a reference marker (positive = active).
struct Confusion {
  std::uint32_t tp = 0, tn = 0, fp = 0, fn = 0;
};

/// A detector's per-signal cache for threshold sweeps: everything that does not depend on the
/// threshold is computed once (spectra for fsd/ltsd); score_at() runs only what does (the gated
/// noise recursion). For threshold-independent detectors it holds the score.
class ScoreCache {
 public:
  virtual ~ScoreCache() = default;
  /// The per-sample score when deciding at `threshold` (the same for all thresholds unless
  /// threshold_dependent()).
  virtual std::vector<double> score_at(double threshold) const = 0;
  /// Confusion counts of (score_at(t) > t) against the reference, one per threshold.
  virtual std::vector<Confusion> sweep(const std::vector<std::uint8_t>& reference,
                                       const std::vector<double>& thresholds) const = 0;
};

class MotionDetector {
 public:
  virtual ~MotionDetector() = default;
  /// One score per input sample (SI input, detector units inside).
  virtual std::vector<double> score(const ImuSeries& series) const = 0;
  /// The configured decision threshold (in the units of the score).
  virtual double threshold() const = 0;
  /// True when the score itself depends on the threshold (fsd/ltsd with gated noise update).
  virtual bool threshold_dependent() const { return false; }
  /// The threshold that keeps this detector's decision when its window is scaled by `ratio` (the
  /// transfer of a tuned operating point to another sampling rate): threshold() unless the score
  /// grows with the window.
  virtual double window_scaled_threshold(double /*ratio*/) const { return threshold(); }
  /// Score and marker at the configured threshold.
  virtual DetectorOutput run(const ImuSeries& series) const;
  /// Confusion counts per threshold; default: one score() and a sorted sweep.
  virtual std::vector<Confusion> sweep(const ImuSeries& series, const std::vector<std::uint8_t>& reference,
                                       const std::vector<double>& thresholds) const;
  /// Per-signal cache for repeated sweeps (e.g. the coarse-then-refined fsd/ltsd thresholds).
  /// Default: holds score(series), sweeps with sorted_sweep.
  virtual std::unique_ptr<ScoreCache> prepare(const ImuSeries& series) const;
};

/// The registered detectors, for the algorithms that run one (the gated filters' marker): the
/// registry hands this to their constructor, so no algorithm includes the registry.
struct DetectorFactory {
  /// Builds a detector by name and parameters; throws ParamError for an unknown name or parameter.
  std::function<std::unique_ptr<MotionDetector>(const std::string& name, const ParamSet& params)> make;
  /// A detector's parameters; nullptr when no detector has that name.
  std::function<const std::vector<ParamSpec>*(const std::string& name)> params;
};

/// Confusion counts of (score > threshold) against the reference for each threshold:
/// one sort, then a binary search per threshold over cumulative label counts.
std::vector<Confusion> sorted_sweep(const std::vector<double>& score, const std::vector<std::uint8_t>& reference,
                                    const std::vector<double>& thresholds);

}  // namespace imubench
