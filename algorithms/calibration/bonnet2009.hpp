// bonnet2009 — Bonnet et al., "Calibration methods for inertial and magnetic sensors", Sens. Actuators A 156,
// 2009, in the Barraud–Lesecq form: v = right singular vector of the smallest singular value of D
// (QR of D, then SVD of the 10x10 R), extraction with the upper Cholesky factor.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Bonnet2009 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
