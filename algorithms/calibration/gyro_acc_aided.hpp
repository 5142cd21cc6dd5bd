// gyro_acc_aided — accelerometer-aided gyroscope calibration (the thesis's proposal; RECONSTRUCTION,
// spec-calibration §5.2, 3-D "gravity" form of imu_tk src/calibration.cpp): needs the session's
// acc_y and a calibrated accelerometer model in session.aiding; rotations about the vertical are
// invisible (warning{ill_conditioned} when the Jacobian says so).
#pragma once

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class GyroAccAided final : public Calibrator {
 public:
  struct Params {
    /// Also fit the bias (default false: the mean over the initial rest, the first pose).
    bool refine_bias = false;
    /// Nominal sensitivity for the start (raw per rad/s); 0 (default): 1 when SI, else from the first gap.
    double nominal_sensitivity = 0.0;
    /// Poses whose reference norm is off the median by more than this fraction are dropped (default 0.0).
    double norm_gate = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit GyroAccAided(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return SensorKind::gyr; }

 private:
  Params p_;
};

}  // namespace imubench
