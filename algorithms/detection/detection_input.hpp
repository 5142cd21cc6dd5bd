// Shared border code of the motion-intensity detectors
// (docs/studies/detection.md#common-conventions): conversion of the SI series into the detector's
// units, the scalar inputs acc/sum/prod/gyr, and the window/frame alignment rules. Detectors
// compute in g and deg/s by default because the published thresholds are defined in those units
// (the declared exception of conventions.hpp).
#pragma once

#include <cstddef>
#include <vector>

#include "algorithms/core/types.hpp"
#include "algorithms/detection/detector_choices.hpp"

namespace imubench::detection {

/// Accelerometer and gyroscope triads in detector units.
struct DetectorSignals {
  std::vector<Vec3> acc, gyr;
  std::size_t size() const { return acc.size(); }
};

/// Factor turning m/s^2 into the detector's acceleration unit (g_dps: 1/9.80665, si: 1).
double acc_scale(Units units);
/// Factor turning rad/s into the detector's rate unit (g_dps: 180/pi, si: 1).
double gyr_scale(Units units);
/// Gravity `gravity_m_s2` expressed in the detector's acceleration unit.
double gravity_in_units(double gravity_m_s2, Units units);

/// Checks SI (raw counts are rejected with a message naming `who`) and converts.
DetectorSignals to_detector_units(const ImuSeries& series, Units units, const char* who);

/// Scalar input of fsd/ltsd/mbgtd/mbcd/frd: acc |a|, sum |a|+|w|, prod |a|*|w|, gyr |w|.
std::vector<double> scalar_input(const DetectorSignals& s, ScalarInput input);

/// First sample of the centred, clamped window of sample n: clamp(n - floor(W/2), 0, L - W).
inline std::size_t centre_start(std::size_t n, std::size_t w, std::size_t len) {
  const std::size_t half = w / 2;
  const std::size_t s = n > half ? n - half : 0;
  const std::size_t last = len - w;
  return s < last ? s : last;
}

/// Effective window: the whole signal when it is shorter than W.
inline std::size_t effective_window(std::size_t w, std::size_t len) { return w < len ? w : len; }

/// Maps per-window-start values `v` (v[s] = statistic of [s, s+W-1], s = 0 .. L-W) to samples
/// by `align`: centre (clamped centred window), authors (window starting at min(n, L-W)), block
/// (non-overlapping blocks [kW, kW+W-1], trailing L mod W samples scored 0).
std::vector<double> map_windows(const std::vector<double>& v, std::size_t w, std::size_t len, Align align);

}  // namespace imubench::detection
