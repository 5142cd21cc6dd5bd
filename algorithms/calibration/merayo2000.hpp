// merayo2000 — Merayo et al., "Scalar calibration of vector magnetometers", Meas. Sci. Technol. 11, 2000.
// Built: the non-iterative linear LS on the quadric D9·v9 = 1 (QR), extracted with d = -1.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Merayo2000 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
