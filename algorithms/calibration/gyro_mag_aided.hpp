// gyro_mag_aided — magnetometer-aided gyroscope calibration (the thesis's proposal; RECONSTRUCTION,
// spec-calibration §5.3): as gyro_acc_aided with the unit calibrated field replacing gravity, poses
// whose field norm is off the session median by more than norm_gate dropped (disturbances).
#pragma once

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class GyroMagAided final : public Calibrator {
 public:
  struct Params {
    /// Also fit the bias (default false: the mean over the initial rest, the first pose).
    bool refine_bias = false;
    /// Nominal sensitivity for the start (raw per rad/s); 0 (default): 1 when SI, else from the first gap.
    double nominal_sensitivity = 0.0;
    /// Poses whose reference norm is off the median by more than this fraction are dropped (default 0.02).
    double norm_gate = 0.02;
  };
  static const ParamTable<Params>& param_table();
  explicit GyroMagAided(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return SensorKind::gyr; }

 private:
  Params p_;
};

}  // namespace imubench
