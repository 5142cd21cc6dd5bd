// rls, rls_r — conventional RLS, P(0) = delta I (Haykin ch. 10), in the thesis's 1-D fusion scheme
// (docs/studies/orientation.md#adaptive-filters): input the integrated gyro angle, desired the
// accelerometer angle, output y = wᵀu, w(0) = e₁. rls_r: the (R) variant (RECONSTRUCTION): desired
// = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg and deg/s (the thesis's
// step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

struct RlsParams : AdaptiveParams {
  RlsParams() { delta = 100.0; }
};

using Rls = AdaptiveMember<AdaptiveKind::rls, false, RlsParams>;
using RlsR = AdaptiveMember<AdaptiveKind::rls, true, RlsParams>;
extern template class AdaptiveMember<AdaptiveKind::rls, false, RlsParams>;
extern template class AdaptiveMember<AdaptiveKind::rls, true, RlsParams>;

}  // namespace imubench
