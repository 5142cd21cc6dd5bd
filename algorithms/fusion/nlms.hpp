// nlms, nlms_r — normalised LMS, in the thesis's 1-D fusion scheme
// (docs/studies/orientation.md#adaptive-filters): input the integrated gyro angle, desired the
// accelerometer angle, output y = wᵀu, w(0) = e₁. nlms_r: the (R) variant (RECONSTRUCTION): desired
// = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg and deg/s (the thesis's
// step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

class Nlms : public AdaptiveLimbFilter {
 public:
  struct Params : AdaptiveParams {
    Params() { mu = 0.1; }
  };
  static const ParamTable<Params>& param_table();
  explicit Nlms(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::nlms, false) {}
};

class NlmsR : public AdaptiveLimbFilter {
 public:
  using Params = Nlms::Params;
  static const ParamTable<Params>& param_table();
  explicit NlmsR(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::nlms, true) {}
};

}  // namespace imubench
