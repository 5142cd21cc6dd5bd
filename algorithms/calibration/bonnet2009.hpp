// bonnet2009 — Bonnet et al., "Calibration methods for inertial and magnetic sensors", Sens. Actuators A 156,
// 2009, in the Barraud–Lesecq form: v = right singular vector of the smallest singular value of D
// (QR of D, then SVD of the 10x10 R), extraction with the upper Cholesky factor.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Bonnet2009 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
  };
  static const ParamTable<Params>& param_table();
  explicit Bonnet2009(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
