// fong2008 — Fong, Ong & Nee, "Methods for in-field user calibration of an inertial measurement unit without
// external equipment", Meas. Sci. Technol. 19, 2008. RECONSTRUCTION of the form
// (docs/studies/calibration.md#reconstructions-and-decisions):
// LM on J1, C = U·diag(k) with U upper unit-diagonal (imu_tk's body-frame form). Its gyro part is
// gyro_acc_aided (docs/studies/calibration.md#accelerometer-aided).
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Fong2008 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
