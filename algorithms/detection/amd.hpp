// AMD: acceleration magnitude detector (Skog et al., IEEE TBME 57(11), 2010; thesis AMD).
// Built: windowed sum T = (1/(sigma_a^2 W)) sum_Omega (|a_k| - g)^2 (default), and `form =
// "olivares2015"`, the authors' 2015 per-sample form T(k) = (|a_k| - 1 g)^2 / (N sigma_a^2), N = W+1
// (spec-detection §2.2); only the latter reaches the thesis's thresholds (~0.001).
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Amd final : public MotionDetector {
 public:
  struct Params {
    /// Window W (samples, >= 2). Default 86: the authors' 2015 operating point = thesis real optimum.
    int window = 86;
    /// sigma_a^2 (detector acc units squared). Default 0.009 g^2 (Skog et al. 2010).
    double var_acc = 0.009;
    /// Decision threshold (score units). Default -1 = the form's default: sum 1.0 (until the first
    /// full run writes the detect_real median here), olivares2015 0.0011 (thesis real optimum).
    double threshold = -1.0;
    /// Gravity magnitude (m/s^2) subtracted from |a| in the sum form. Default 9.80665.
    double gravity_m_s2 = 9.80665;
    /// "sum" (Skog windowed sum, default) or "olivares2015" (authors' per-sample form, ignores align).
    std::string form = "sum";
    /// "centre" (default), "authors" or "block" (pyshoe).
    std::string align = "centre";
    /// "g_dps" (default) or "si": the units of var_acc and the score.
    std::string units = "g_dps";
  };
  static const ParamTable<Params>& param_table();
  explicit Amd(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override;

 private:
  Params p_;
};

}  // namespace imubench
