// qrdrls, qrdrls_r — QR-decomposition RLS with Givens rotations (Haykin ch. 15), in the thesis's
// 1-D fusion scheme (docs/studies/orientation.md#adaptive-filters): input the integrated gyro
// angle, desired the accelerometer angle, output y = wᵀu, w(0) = e₁. qrdrls_r: the (R) variant
// (RECONSTRUCTION): desired = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg
// and deg/s (the thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

struct QrdRlsParams : AdaptiveParams {
  QrdRlsParams() { delta = 10.0; }
};

using QrdRls = AdaptiveMember<AdaptiveKind::qrdrls, false, QrdRlsParams>;
using QrdRlsR = AdaptiveMember<AdaptiveKind::qrdrls, true, QrdRlsParams>;
extern template class AdaptiveMember<AdaptiveKind::qrdrls, false, QrdRlsParams>;
extern template class AdaptiveMember<AdaptiveKind::qrdrls, true, QrdRlsParams>;

}  // namespace imubench
