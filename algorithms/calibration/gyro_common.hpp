// Shared pieces of the gyroscope procedures (spec-calibration §5): static bias, saturation check,
// integration with explicit dt.
#pragma once

#include "algorithms/core/calibrator.hpp"

namespace imubench::calib {

/// Sample-weighted mean of the gyro over the session's static poses.
Vec3 gyro_static_bias(const CalibSession& s);
/// ∫(y - b)dt over [begin, end) by the trapezoid rule on t_s.
Vec3 integrate_trapezoid(const CalibSession& s, std::size_t begin, std::size_t end, const Vec3& b);
/// failed{bad_input} when a sample in [begin, end) lies within 0.5 % of the segment's rails
/// (the largest |value| in the whole session is taken as the rail when none is declared).
Status check_saturation(const CalibSession& s, std::size_t begin, std::size_t end, double rail = 0.0);

}  // namespace imubench::calib
