// merayo2000 — Merayo et al., "Scalar calibration of vector magnetometers", Meas. Sci. Technol. 11, 2000.
// Built: the non-iterative linear LS on the quadric D9·v9 = 1 (QR), extracted with d = -1.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Merayo2000 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
  };
  static const ParamTable<Params>& param_table();
  explicit Merayo2000(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
