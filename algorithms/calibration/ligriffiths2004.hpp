// ligriffiths2004 — Li & Griffiths, "Least squares ellipsoid specific fitting", GMP 2004. Built: the quadric fit with
// the ellipsoid constraint 4J - I² = 1 (largest generalised eigenvalue), symmetric extraction; also
// the common initial guess of every iterative method
// (docs/studies/calibration.md#common-initial-guess).
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Ligriffiths2004 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
