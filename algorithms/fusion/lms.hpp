// lms, lms_r — Widrow & Hoff LMS (Haykin, Adaptive Filter Theory), in the thesis's 1-D fusion
// scheme (docs/studies/orientation.md#adaptive-filters): input the integrated gyro angle, desired
// the accelerometer angle, output y = wᵀu, w(0) = e₁. lms_r: the (R) variant (RECONSTRUCTION):
// desired = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg and deg/s (the
// thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

class Lms : public AdaptiveLimbFilter {
 public:
  struct Params : AdaptiveParams {
    Params() { mu = 1e-6; }
  };
  static const ParamTable<Params>& param_table();
  explicit Lms(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::lms, false) {}
};

class LmsR : public AdaptiveLimbFilter {
 public:
  using Params = Lms::Params;
  static const ParamTable<Params>& param_table();
  explicit LmsR(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::lms, true) {}
};

}  // namespace imubench
