// gyro_known_angle — the 1-D known-angle gyroscope calibration (spec-calibration §5.1, the per-axis
// form of Ferraris et al. 1995's rotations): bias = mean of the static poses, each of >= 4 turns of
// a told angle gives k = ∫(ω_raw - b)dt / Θ along its axis; k per axis = mean over its turns.
#pragma once

#include <string>

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class GyroKnownAngle final : public Calibrator {
 public:
  struct Params {
    /// Fewest turns in total (default 4, spec §5.1); every axis needs at least one.
    int min_turns = 4;
    /// Angle told for turns whose session carries none (deg); 0 (default): the session's told_rad is required.
    double told_angle_deg = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit GyroKnownAngle(const Params& p) : p_(p) {}
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return SensorKind::gyr; }

 private:
  Params p_;
};

}  // namespace imubench
