// gyro_mag_aided — magnetometer-aided gyroscope calibration (the thesis's proposal; RECONSTRUCTION,
// docs/calibration-gyro.md): as gyro_acc_aided with the unit calibrated field replacing gravity, poses
// whose field norm is off the session median by more than norm_gate dropped (disturbances).
#pragma once

#include "algorithms/calibration/gyro_aided.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class GyroMagAided final : public Calibrator {
 public:
  /// AidedParams with norm_gate = 0.02 by default (field norm within 2 % of the median).
  struct Params : calib::AidedParams {
    Params() { norm_gate = 0.02; }
  };
  static const ParamTable<Params>& param_table();
  explicit GyroMagAided(const Params& p) : p_(p) {}
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return SensorKind::gyr; }

 private:
  Params p_;
};

}  // namespace imubench
