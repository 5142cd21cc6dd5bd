// gyro_acc_aided — accelerometer-aided gyroscope calibration (the thesis's proposal, Olivares et al.
// ICTM 2009; RECONSTRUCTION, docs/calibration-gyro.md, in the 3-D "gravity" form of imu_tk's
// src/calibration.cpp, Tedaldi et al. ICRA 2014): needs the session's acc_y and a calibrated
// accelerometer model in session.aiding; rotations about the vertical are invisible
// (warning{ill_conditioned} when the Jacobian says so).
#pragma once

#include "algorithms/calibration/gyro_aided.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class GyroAccAided final : public Calibrator {
 public:
  /// AidedParams (refine_bias, nominal_sensitivity, norm_gate = 0: no gate on gravity).
  struct Params : calib::AidedParams {};
  static const ParamTable<Params>& param_table();
  explicit GyroAccAided(const Params& p) : p_(p) {}
  static Descriptor describe();
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return SensorKind::gyr; }

 private:
  Params p_;
};

}  // namespace imubench
