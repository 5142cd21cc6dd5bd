// gebre2006 — Gebre-Egziabher et al., "Calibration of strapdown magnetometers in magnetic field domain",
// J. Aerosp. Eng. 19, 2006. Built: step 1 pseudo-linear LS of the axis-aligned ellipsoid
// (RECONSTRUCTION of its exact form, docs/studies/calibration.md#reconstructions-and-decisions),
// step 2 LM on J1 with C lower-triangular.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Gebre2006 final : public calib::NormCalibrator<> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table() { return calib::norm_param_table(); }
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
