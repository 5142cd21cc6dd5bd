// FRD: filter, rectify, detect (thesis of A. Olivares, v(n) = LPF{REC[HPF(x)]}). RECONSTRUCTION:
// the thesis gives only that chain; docs/studies/detection.md#filter-rectify-detect-frd fixes
// Butterworth high-pass (order 4, 0.3 Hz), full-wave rectification (abs or square), Butterworth
// low-pass (order 2, 1 Hz), both zero-phase as scipy.signal.sosfiltfilt. Score = filter output; no
// window. O(L).
#pragma once

#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/detection/detector_choices.hpp"

namespace imubench {

class Frd final : public MotionDetector {
 public:
  enum class Rect { abs, square };
  struct Params {
    /// High-pass order. Default 4 (reconstruction).
    int hp_order = 4;
    /// High-pass cut-off (Hz, < fs/2). Default 0.3 (reconstruction).
    double hp_hz = 0.3;
    /// Low-pass order. Default 2 (reconstruction).
    int lp_order = 2;
    /// Low-pass cut-off (Hz, < fs/2). Default 1.0 (reconstruction).
    double lp_hz = 1.0;
    /// Rectification: abs (default) or square.
    Rect rect = Rect::abs;
    /// Decision threshold (input units, squared for rect = square). Default 0.05 (reconstruction,
    /// no thesis value).
    double threshold = 0.05;
    /// Scalar input: acc, sum, prod, gyr (detector units). Default acc.
    detection::ScalarInput input = detection::ScalarInput::acc;
    /// g_dps (default) or si.
    detection::Units units = detection::Units::g_dps;
  };
  static const ParamTable<Params>& param_table();
  explicit Frd(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }

 private:
  Params p_;
};

}  // namespace imubench
