// mnlms, mnlms_r — running-power normalised LMS (RECONSTRUCTION: the thesis names it without
// equations), in the thesis's 1-D fusion scheme (docs/studies/orientation.md#adaptive-filters):
// input the integrated gyro angle, desired the accelerometer angle, output y = wᵀu, w(0) = e₁.
// mnlms_r: the (R) variant (RECONSTRUCTION): desired = gyro drift θg − θa, angle = θg − y.
// Unit exception: computes in deg and deg/s (the thesis's step sizes); inputs/outputs SI.
#pragma once

#include "algorithms/fusion/adaptive_filter.hpp"

namespace imubench {

// μ default 0.1, not 1e-3: this reconstruction divides by L σ² ≈ uᵀu, so μ has the NLMS
// meaning and 1e-3 adapts 100x slower than nlms (9.4 deg static error after 20 s under a
// 0.5 deg/s gyro bias, tests/fusion/test_filters_registry.cpp); tuned runs use the grid anyway.
struct MnlmsParams : AdaptiveParams {
  MnlmsParams() { mu = 0.1; }
};

using Mnlms = AdaptiveMember<AdaptiveKind::mnlms, false, MnlmsParams>;
using MnlmsR = AdaptiveMember<AdaptiveKind::mnlms, true, MnlmsParams>;
extern template class AdaptiveMember<AdaptiveKind::mnlms, false, MnlmsParams>;
extern template class AdaptiveMember<AdaptiveKind::mnlms, true, MnlmsParams>;

}  // namespace imubench
