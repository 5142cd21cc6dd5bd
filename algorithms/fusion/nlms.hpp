// nlms, nlms_r — normalised LMS, in the thesis's 1-D fusion scheme
// (docs/studies/orientation.md#adaptive-filters): input the integrated gyro angle, desired the
// accelerometer angle, output y = wᵀu, w(0) = e₁. nlms_r: the (R) variant (RECONSTRUCTION): desired
// = gyro drift θg − θa, angle = θg − y. Unit exception: computes in deg and deg/s (the thesis's
// step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

struct NlmsParams : AdaptiveParams {
  NlmsParams() { mu = 0.1; }
};

using Nlms = AdaptiveMember<AdaptiveKind::nlms, false, NlmsParams>;
using NlmsR = AdaptiveMember<AdaptiveKind::nlms, true, NlmsParams>;
extern template class AdaptiveMember<AdaptiveKind::nlms, false, NlmsParams>;
extern template class AdaptiveMember<AdaptiveKind::nlms, true, NlmsParams>;

}  // namespace imubench
