// hrls, hrls_r — inverse-QR (Householder) RLS on the square root of P (Haykin; Sayed & Kailath
// 1994), in the thesis's 1-D fusion scheme (docs/studies/orientation.md#adaptive-filters): input
// the integrated gyro angle, desired the accelerometer angle, output y = wᵀu, w(0) = e₁.
// hrls_r: the (R) variant (RECONSTRUCTION): desired = gyro drift θg − θa, angle = θg − y.
// Unit exception: computes in deg and deg/s (the thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

class Hrls : public AdaptiveLimbFilter {
 public:
  struct Params : AdaptiveParams {
    Params() { delta = 10.0; }
  };
  static const ParamTable<Params>& param_table();
  explicit Hrls(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::hrls, false) {}
  static Descriptor describe() { return describe_rls(true); }
};

class HrlsR : public AdaptiveLimbFilter {
 public:
  using Params = Hrls::Params;
  static const ParamTable<Params>& param_table();
  explicit HrlsR(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::hrls, true) {}
  static Descriptor describe() { return describe_rls(false); }
};

}  // namespace imubench
