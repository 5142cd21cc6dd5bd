// lms, lms_r — Widrow & Hoff LMS (Haykin, Adaptive Filter Theory), in the thesis's 1-D fusion
// scheme (docs/studies/orientation.md#adaptive-filters): input the integrated gyro angle, desired
// the accelerometer angle, output y = wᵀu, w(0) = e₁. lms_r: the (R) variant (RECONSTRUCTION):
// desired = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg and deg/s (the
// thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

struct LmsParams : AdaptiveParams {
  LmsParams() { mu = 1e-6; }
};

using Lms = AdaptiveMember<AdaptiveKind::lms, false, LmsParams>;
using LmsR = AdaptiveMember<AdaptiveKind::lms, true, LmsParams>;
extern template class AdaptiveMember<AdaptiveKind::lms, false, LmsParams>;
extern template class AdaptiveMember<AdaptiveKind::lms, true, LmsParams>;

}  // namespace imubench
