// Parameter lanes of the angle/bias Kalman filter (angle_kalman.hpp; param_lanes.hpp): up to
// kParamLanes AngleKalman recursions on the same inputs, each with its own noise terms (the kf's
// α, β; kf_dynamic's two sets, switched per sample by a marker shared by the lanes), one per SIMD
// lane. Each lane performs AngleKalman::step's operations in its order, so it gives that filter's
// angles bit for bit (tests/fusion/test_param_lanes.cpp); step()'s branches (frozen and the same
// model: the steady map, else the full step, then the freeze test) are selects per lane.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/core/isa_levels.hpp"
#include "algorithms/core/param_lanes.hpp"
#include "algorithms/fusion/angle_kalman.hpp"

namespace imubench {

/// The noise terms of every lane for each of two sets (set 1 only where a marker selects it).
struct AngleKalmanLaneNoise {
  double q_th[2][kParamLanes] = {}, q_b[2][kParamLanes] = {}, r[2][kParamLanes] = {};
};

/// Steps 1..kParamLanes filters, each initialised (AngleKalman::init) and never stepped, over n
/// samples: w (deg/s), z (deg), dt (s); set[k] (0 or 1; nullptr: all 0) picks sample k's noise set.
/// th[k * kParamLanes + i] is filters[i]'s angle after sample k (columns past filters.size():
/// undefined). The filters are not changed.
void run_angle_kalman_lanes(const std::vector<const AngleKalman*>& filters, const AngleKalmanLaneNoise& noise, const double* w,
                            const double* z, const double* dt, const std::uint8_t* set, std::size_t n, bool joseph, double* th,
                            IsaLevel level);

}  // namespace imubench
