// MBGTD: memory-based graph-theoretic detector (thesis proposal of A. Olivares, after Nikovski &
// Jain, "Memory-based algorithms for abrupt change detection in sensor data streams", IEEE INDIN
// 2007), docs/studies/detection.md#memory-based-detectors-mbgtd-and-mbcd. Built: `norm = sum`
// (default, the unnormalised sum the thesis thresholds and the authors' code belong to) T = max_j
// sum_{p<j} sum_{q>=j} d_pq, O(N) per sample; `norm = mean` (the slide's normalised C_ij) and
// `norm = pyshoe` (utiasSTARS/pyshoe's MBGTD).
#pragma once

#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/detection/detector_choices.hpp"
#include "algorithms/detection/memory_common.hpp"

namespace imubench {

class Mbgtd final : public MotionDetector {
 public:
  using Norm = detection::MbgtdNorm;
  enum class Space { scalar, vec3 };
  struct Params {
    /// Buffer length N = W (samples, >= 2). Default 13 (thesis real optimum 13.18).
    int window = 13;
    /// Decision threshold (input units x samples^2 for sum). Default 1.55 (thesis MBGTD-ACC, |a| in g).
    double threshold = 1.55;
    /// sum (default), mean (normalised C_ij) or pyshoe.
    Norm norm = Norm::sum;
    /// scalar (|x_p - x_q| on `input`, default) or vec3 (|a_p - a_q| on the acceleration vector).
    Space space = Space::scalar;
    /// Scalar input: acc, sum, prod, gyr (detector units). Default acc.
    detection::ScalarInput input = detection::ScalarInput::acc;
    /// centre (default) or authors (buffer end, first N-1 samples 0; pyshoe norm: buffer start,
    /// last N-1 samples 1.0).
    detection::Align align = detection::Align::centre;
    /// g_dps (default) or si.
    detection::Units units = detection::Units::g_dps;
  };
  static const ParamTable<Params>& param_table();
  explicit Mbgtd(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }
  /// The summed norm grows with the square of the window (pairs of samples).
  double window_scaled_threshold(double ratio) const override {
    return p_.norm == Norm::sum ? p_.threshold * (ratio * ratio) : p_.threshold;
  }

 private:
  Params p_;
};

}  // namespace imubench
