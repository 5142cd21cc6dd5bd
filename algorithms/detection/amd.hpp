// AMD: acceleration magnitude detector (Skog et al., IEEE TBME 57(11), 2010; thesis AMD).
// Built: windowed sum T = (1/(sigma_a^2 W)) sum_Omega (|a_k| - g)^2 (default), and `form =
// "olivares2015"`, the authors' 2015 per-sample form T(k) = (|a_k| - 1 g)^2 / (N sigma_a^2), N = W+1
// (docs/studies/detection.md#magnitude-detectors-amvd-amd-ared-and-shod); only the latter reaches
// the thesis's thresholds (~0.001).
#pragma once

#include "algorithms/core/params.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

class Amd final : public detection::MagnitudeDetector<detection::MagnitudeKind::amd> {
 public:
  struct Params : detection::MagnitudeParams {
    Params() {
      window = 86;       // the authors' 2015 operating point = the thesis's real-data optimum
      var_acc = 0.009;   // g^2 (Skog et al. 2010)
      threshold = -1.0;  // the form's default: sum 1.0, olivares2015 0.0011 (the thesis's real-data optimum)
    }
  };
  static const ParamTable<Params>& param_table();
  explicit Amd(const Params& p) : MagnitudeDetector(p) {}
  /// A negative threshold means the form's default.
  double threshold() const override;
};

}  // namespace imubench
