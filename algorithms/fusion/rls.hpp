// rls, rls_r — conventional RLS, P(0) = delta I (Haykin ch. 10), in the thesis's 1-D fusion scheme
// (docs/studies/orientation.md#adaptive-filters): input the integrated gyro angle, desired the
// accelerometer angle, output y = wᵀu, w(0) = e₁. rls_r: the (R) variant (RECONSTRUCTION): desired
// = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg and deg/s (the thesis's
// step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

class Rls : public AdaptiveLimbFilter {
 public:
  struct Params : AdaptiveParams {
    Params() { delta = 100.0; }
  };
  static const ParamTable<Params>& param_table();
  explicit Rls(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::rls, false) {}
  static Descriptor describe() { return describe_rls(true); }
};

class RlsR : public AdaptiveLimbFilter {
 public:
  using Params = Rls::Params;
  static const ParamTable<Params>& param_table();
  explicit RlsR(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::rls, true) {}
  static Descriptor describe() { return describe_rls(false); }
};

}  // namespace imubench
