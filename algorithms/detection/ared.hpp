// ARED: angular rate energy detector (Skog et al., IEEE TBME 57(11), 2010; thesis ARED).
// Built: windowed sum T = (1/(sigma_w^2 W)) sum_Omega |w_k|^2 (default, var_gyr = 1 (deg/s)^2), and
// `form = "olivares2015"`, the authors' per-sample form T(k) = |w_k|^2 / N, N = W+1, unscaled as in
// their code (spec-detection §2.2).
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Ared final : public MotionDetector {
 public:
  struct Params {
    /// Window W (samples, >= 2). Default 8: the authors' 2015 operating point = thesis real optimum.
    int window = 8;
    /// sigma_w^2 (detector rate units squared: (deg/s)^2 or (rad/s)^2). Default 1; unused by olivares2015.
    double var_gyr = 1.0;
    /// Decision threshold (score units). Default 38.3, the thesis's real-data optimum.
    double threshold = 38.3;
    /// "sum" (Skog windowed sum, default) or "olivares2015" (authors' per-sample form, ignores align).
    std::string form = "sum";
    /// "centre" (default), "authors" or "block" (pyshoe).
    std::string align = "centre";
    /// "g_dps" (default) or "si": the units of var_gyr and the score.
    std::string units = "g_dps";
  };
  static const ParamTable<Params>& param_table();
  explicit Ared(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }

 private:
  Params p_;
};

}  // namespace imubench
