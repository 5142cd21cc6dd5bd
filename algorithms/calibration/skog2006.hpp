// skog2006 — Skog & Händel, "Calibration of a MEMS inertial measurement unit", IMEKO XVIII 2006. Built: LM on
// J1 over >= 9 static pose means, C = (S·T(alpha, beta, gamma))^-1; the Earth-rate gyro step is
// omitted (MEMS gyros cannot resolve it).
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Skog2006 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
