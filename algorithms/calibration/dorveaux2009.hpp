// dorveaux2009 — Dorveaux et al., "Iterative calibration method for inertial and magnetic sensors", IEEE CDC 2009.
// Built: the fixed-point affine LS (12 unknowns per iteration) on the points pushed towards the unit
// sphere, the maps composed and scaled by ref; the free rotation makes it a 9-parameter result.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Dorveaux2009 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
    /// Largest number of fixed-point iterations (default 500; more -> no_convergence).
    int max_iterations = 500;
    /// Stop when ‖A_k - I‖_F + ‖c_k‖ < tolerance (default 1e-12).
    double tolerance = 1e-12;
  };
  static const ParamTable<Params>& param_table();
  explicit Dorveaux2009(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
