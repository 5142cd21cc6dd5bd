// SHOD: stance hypothesis optimal detector / SHOE (Skog et al., IEEE TBME 57(11), 2010; thesis SHOD).
// Built: windowed sum T = (1/W) sum_Omega [|a_k - g abar/|abar||^2/sigma_a^2 + |w_k|^2/sigma_w^2]
// (default), and `form = "olivares2015"`, the authors' per-sample form with N = W+1 and g = 1 g
// (docs/studies/detection.md#magnitude-detectors-amvd-amd-ared-and-shod). With units = "si", align
// = "block", W = 5 it is pyshoe's SHOE.
#pragma once

#include "algorithms/core/params.hpp"
#include "algorithms/detection/magnitude_window.hpp"

namespace imubench {

class Shod final : public detection::MagnitudeDetector<detection::MagnitudeKind::shod> {
 public:
  struct Params : detection::MagnitudeParams {
    Params() {
      window = 19;       // the authors' 2015 operating point = the thesis's real-data optimum
      var_acc = 0.009;   // g^2 (Skog et al. 2010)
      var_gyr = 5.0;     // (deg/s)^2, sigma_w = 2.2 deg/s
      threshold = 2.40;  // the thesis's real-data optimum
    }
  };
  static const ParamTable<Params>& param_table();
  explicit Shod(const Params& p) : MagnitudeDetector(p) {}
  static Descriptor describe();
};

}  // namespace imubench
