// jurman2007 — Jurman et al., "Calibration and data fusion solution for the miniature attitude and heading
// reference system", Sens. Actuators A 138, 2007. RECONSTRUCTION
// (docs/studies/calibration.md#jurman2007): linear LS quadric fit with the trace constraint a + b +
// c = 1 (c substituted, 9 unknowns), eigen-decomposition of Q̂.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Jurman2007 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
