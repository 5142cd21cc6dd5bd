// SHOD: stance hypothesis optimal detector / SHOE (Skog et al., IEEE TBME 57(11), 2010; thesis SHOD).
// Built: windowed sum T = (1/W) sum_Omega [|a_k - g abar/|abar||^2/sigma_a^2 + |w_k|^2/sigma_w^2]
// (default), and `form = "olivares2015"`, the authors' per-sample form with N = W+1 and g = 1 g
// (spec-detection §2.2). With units = "si", align = "block", W = 5 it is pyshoe's SHOE.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Shod final : public MotionDetector {
 public:
  struct Params {
    /// Window W (samples, >= 2). Default 19: the authors' 2015 operating point = thesis real optimum.
    int window = 19;
    /// sigma_a^2 (detector acc units squared). Default 0.009 g^2 (Skog et al. 2010).
    double var_acc = 0.009;
    /// sigma_w^2 (detector rate units squared). Default 5 (deg/s)^2 (sigma_w = 2.2 deg/s).
    double var_gyr = 5.0;
    /// Decision threshold (score units). Default 2.40, the thesis's real-data optimum.
    double threshold = 2.40;
    /// Gravity magnitude (m/s^2) of the sum form. Default 9.80665 (rig 9.797024, pyshoe 9.8029).
    double gravity_m_s2 = 9.80665;
    /// "sum" (Skog windowed sum, default) or "olivares2015" (authors' per-sample form, ignores align).
    std::string form = "sum";
    /// "centre" (default), "authors" or "block" (pyshoe).
    std::string align = "centre";
    /// "g_dps" (default) or "si": the units of var_acc, var_gyr and the score.
    std::string units = "g_dps";
  };
  static const ParamTable<Params>& param_table();
  explicit Shod(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }

 private:
  Params p_;
};

}  // namespace imubench
