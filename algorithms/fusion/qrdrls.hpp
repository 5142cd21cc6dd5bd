// qrdrls, qrdrls_r — QR-decomposition RLS with Givens rotations (Haykin ch. 15), in the thesis's
// 1-D fusion scheme (docs/studies/orientation.md#adaptive-filters): input the integrated gyro
// angle, desired the accelerometer angle, output y = wᵀu, w(0) = e₁. qrdrls_r: the (R) variant
// (RECONSTRUCTION): desired = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg
// and deg/s (the thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

class QrdRls : public AdaptiveLimbFilter {
 public:
  struct Params : AdaptiveParams {
    Params() { delta = 10.0; }
  };
  static const ParamTable<Params>& param_table();
  explicit QrdRls(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::qrdrls, false) {}
  static Descriptor describe() { return describe_rls(true); }
};

class QrdRlsR : public AdaptiveLimbFilter {
 public:
  using Params = QrdRls::Params;
  static const ParamTable<Params>& param_table();
  explicit QrdRlsR(const Params& p) : AdaptiveLimbFilter(p, AdaptiveKind::qrdrls, true) {}
  static Descriptor describe() { return describe_rls(false); }
};

}  // namespace imubench
