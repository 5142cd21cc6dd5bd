// hrls, hrls_r — inverse-QR (Householder) RLS on the square root of P (Haykin; Sayed & Kailath
// 1994), in the thesis's 1-D fusion scheme (docs/studies/orientation.md#adaptive-filters): input
// the integrated gyro angle, desired the accelerometer angle, output y = wᵀu, w(0) = e₁.
// hrls_r: the (R) variant (RECONSTRUCTION): desired = gyro drift θg − θa, angle = θg − y.
// Unit exception: computes in deg and deg/s (the thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

struct HrlsParams : AdaptiveParams {
  HrlsParams() { delta = 10.0; }
};

using Hrls = AdaptiveMember<AdaptiveKind::hrls, false, HrlsParams>;
using HrlsR = AdaptiveMember<AdaptiveKind::hrls, true, HrlsParams>;
extern template class AdaptiveMember<AdaptiveKind::hrls, false, HrlsParams>;
extern template class AdaptiveMember<AdaptiveKind::hrls, true, HrlsParams>;

}  // namespace imubench
