// AMVD: acceleration moving variance detector (Skog, Händel, Nilsson, Rantakokko, "Zero-velocity
// detection — an algorithm evaluation", IEEE TBME 57(11), 2010; thesis of A. Olivares, ch. 4).
// Built: the windowed sum T = (1/(sigma_a^2 W)) sum_Omega |a_k - abar|^2 (default, var_acc = 1 as
// the thesis formula has no sigma), and `form = "olivares2015"`, the per-sample form of the authors'
// 2015 MATLAB code as described in
// docs/studies/detection.md#magnitude-detectors-amvd-amd-ared-and-shod. Blind to a constant tilt by
// construction.
#pragma once

#include "algorithms/core/params.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

class Amvd final : public detection::MagnitudeDetector<detection::MagnitudeKind::amvd> {
 public:
  struct Params : detection::MagnitudeParams {
    Params() {
      window = 16;         // the authors' 2015 operating point = the thesis's real-data optimum
      threshold = 0.0173;  // the thesis's real-data optimum; var_acc = 1: the thesis formula has no sigma
    }
  };
  static const ParamTable<Params>& param_table();
  explicit Amvd(const Params& p) : MagnitudeDetector(p) {}
};

}  // namespace imubench
