// The stated reference rules for real recordings that have no direct rest/motion truth
// (docs/studies/detection.md#real-recordings-and-their-references): the rig's intensity from the
// reference angle rate, and pyshoe's `vicon_speed` from the motion-capture positions. Public so the
// detection and orientation studies (high/low scoring sets) use the same builder the loaders use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/core/types.hpp"

namespace imubench::datasets {

/// Central difference × fs (one-sided at the two ends); NaN where a needed neighbour is NaN.
std::vector<double> central_difference_rate(const std::vector<double>& x, double fs_hz);
/// RMS over a centred window of `window` samples (odd), clamped at the edges, NaN samples skipped
/// (NaN when the whole window is NaN).
std::vector<double> centred_rms(const std::vector<double>& x, std::size_t window);

/// Rig rule: rate = central difference of the reference angle (deg) × 40 Hz; r = centred 41-sample
/// RMS of the rate (deg/s). Returns r.
std::vector<double> rig_rate_rms_deg_s(const std::vector<double>& angle_deg, double fs_hz = 40.0, std::size_t window = 41);
/// 1 where r > threshold (35 deg/s, the rig's stated rule); NaN r counts as 0.
std::vector<std::uint8_t> above(const std::vector<double>& r, double threshold);

/// pyshoe's VICON speed: per axis m(k) = mean(gt[k-3..k+1]) for 3 <= k <= L-4 (0-based), edges
/// copy the nearest computed value; v(k) = |m(k+1) - m(k)| / (ts(k+1) - ts(k)), v(L-1) = v(L-2).
std::vector<double> vicon_speed(const std::vector<Vec3>& gt, const std::vector<double>& ts);

}  // namespace imubench::datasets
