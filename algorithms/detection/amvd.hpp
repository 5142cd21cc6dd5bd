// AMVD: acceleration moving variance detector (Skog, Händel, Nilsson, Rantakokko, "Zero-velocity
// detection — an algorithm evaluation", IEEE TBME 57(11), 2010; thesis of A. Olivares, ch. 4).
// Built: the windowed sum T = (1/(sigma_a^2 W)) sum_Omega |a_k - abar|^2 (default, var_acc = 1 as
// the thesis formula has no sigma), and `form = "olivares2015"`, the per-sample form of the authors'
// 2015 MATLAB code as described in spec-detection §2.2. Blind to a constant tilt by construction.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Amvd final : public MotionDetector {
 public:
  struct Params {
    /// Window W (samples, >= 2). Default 16: the authors' 2015 operating point = thesis real optimum.
    int window = 16;
    /// sigma_a^2 (detector acc units squared: g^2 or (m/s^2)^2). Default 1 (thesis formula).
    double var_acc = 1.0;
    /// Decision threshold (score units). Default 0.0173, the thesis's real-data optimum.
    double threshold = 0.0173;
    /// "sum" (Skog windowed sum, default) or "olivares2015" (authors' per-sample form, ignores align).
    std::string form = "sum";
    /// "centre" (default), "authors" (window starting at the sample) or "block" (pyshoe).
    std::string align = "centre";
    /// "g_dps" (default: g, deg/s) or "si" (m/s^2, rad/s): the units of var_acc and the score.
    std::string units = "g_dps";
  };
  static const ParamTable<Params>& param_table();
  explicit Amvd(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }

 private:
  Params p_;
};

}  // namespace imubench
