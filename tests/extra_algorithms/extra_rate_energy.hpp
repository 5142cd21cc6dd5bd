// extra_rate_energy — an example detector added outside algorithms/ (the proof test): the mean of
// |ω|² over a centred window, active when above a threshold (the angular-rate energy test of Skog
// et al., IEEE TBME 57(11), 2010, without its noise normalisation).
#pragma once

#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class ExtraRateEnergy final : public MotionDetector {
 public:
  struct Params {
    /// Window W (samples, >= 1). Default 15.
    int window = 15;
    /// Decision threshold on the mean |ω|² ((rad/s)²). Default 0.01.
    double threshold = 0.01;
  };
  static const ParamTable<Params>& param_table();
  explicit ExtraRateEnergy(const Params& p) : p_(p) {}
  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }

 private:
  Params p_;
};

}  // namespace imubench
