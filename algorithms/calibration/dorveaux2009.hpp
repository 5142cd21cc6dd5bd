// dorveaux2009 — Dorveaux et al., "Iterative calibration method for inertial and magnetic sensors", IEEE CDC 2009.
// Built: the fixed-point affine LS (12 unknowns per iteration) on the points pushed towards the unit
// sphere, the maps composed and scaled by ref; the free rotation makes it a 9-parameter result.
// On six positions it stops with failed{no_convergence} (message: the measured contraction rate):
// the step falls to 1e-6 in ~20 iterations, then shrinks by only ~1 - 1e-4 per iteration, because
// the cross-axis terms it still moves are fixed by the placement error alone (0.5 deg: ~7.6e4
// iterations to 1e-10; exact six directions: never). Test Dorveaux2009.* shows it.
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
