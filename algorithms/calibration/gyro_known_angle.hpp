// gyro_known_angle — the 1-D known-angle gyroscope calibration (docs/calibration-gyro.md, the per-axis
// form of Ferraris et al. 1995's rotations): bias = mean of the static poses, each of >= 4 turns of
// a told angle gives k = ∫(ω_raw - b)dt / Θ along its axis; k per axis = mean over its turns.
// Variant temp_order = 1 | 2 (ours): the bias is b(T), fitted on the static poses as gyro_temp_bias
// does, and b(T_n) is subtracted sample by sample inside the turn integrals; the result
// carries it as extra "temp_bias".
#pragma once

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

struct GyroKnownAngleParams {
  /// Fewest turns in total (default 4); every axis needs at least one.
  int min_turns = 4;
  /// Angle told for turns whose session carries none (deg); 0 (default): the session's told_rad is required.
  double told_angle_deg = 0.0;
  /// Bias model: 0 (default) the mean of the static poses; 1 or 2 a b(T) polynomial of that order
  /// over the poses' temperatures (needs temp_c and a span >= 2 degC).
  int temp_order = 0;
};

class GyroKnownAngle final : public TriadCalibrator<GyroKnownAngleParams, SensorKind::gyr> {
 public:
  using TriadCalibrator::TriadCalibrator;
  static const ParamTable<Params>& param_table();
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
