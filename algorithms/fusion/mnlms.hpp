// mnlms, mnlms_r — running-power normalised LMS (RECONSTRUCTION: the thesis names it without
// equations), in the thesis's 1-D fusion scheme (docs/studies/orientation.md#adaptive-filters):
// input the integrated gyro angle, desired the accelerometer angle, output y = wᵀu, w(0) = e₁.
// mnlms_r: the (R) variant (RECONSTRUCTION): desired = gyro drift θg − θa, angle = θg − y.
// Unit exception: computes in deg and deg/s (the thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

class Mnlms : public AdaptiveLimbFilter {
 public:
  // μ default 0.1, not 1e-3: this reconstruction divides by L σ² ≈ uᵀu, so μ has the NLMS
  // meaning and 1e-3 adapts 100x slower than nlms (9.4 deg static error after 20 s under a
  // 0.5 deg/s gyro bias, tests/fusion/test_filters_registry.cpp); tuned runs use the grid anyway.
  struct Params : AdaptiveParams {
    Params() { mu = 0.1; }
  };
  static const ParamTable<Params>& param_table();
  explicit Mnlms(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::mnlms, false) {}
};

class MnlmsR : public AdaptiveLimbFilter {
 public:
  using Params = Mnlms::Params;
  static const ParamTable<Params>& param_table();
  explicit MnlmsR(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::mnlms, true) {}
};

}  // namespace imubench
