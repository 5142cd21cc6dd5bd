// ARED: angular rate energy detector (Skog et al., IEEE TBME 57(11), 2010; thesis ARED).
// Built: windowed sum T = (1/(sigma_w^2 W)) sum_Omega |w_k|^2 (default, var_gyr = 1 (deg/s)^2), and
// `form = "olivares2015"`, the authors' per-sample form T(k) = |w_k|^2 / N, N = W+1, unscaled as in
// their code (docs/studies/detection.md#magnitude-detectors-amvd-amd-ared-and-shod).
#pragma once

#include "algorithms/core/params.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

class Ared final : public detection::MagnitudeDetector<detection::MagnitudeKind::ared> {
 public:
  struct Params : detection::MagnitudeParams {
    Params() {
      window = 8;        // the authors' 2015 operating point = the thesis's real-data optimum
      threshold = 38.3;  // the thesis's real-data optimum; var_gyr = 1 (unused by olivares2015)
    }
  };
  static const ParamTable<Params>& param_table();
  explicit Ared(const Params& p) : MagnitudeDetector(p) {}
};

}  // namespace imubench
