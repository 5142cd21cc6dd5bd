// lotters1998 — Lötters et al., "Procedure for in-use calibration of triaxial accelerometers in medical
// applications", Sens. Actuators A 68, 1998. Built: model u = S^-1 (y - b) (6 parameters), batch LM on
// J1 over quasi-static poses (default) or the recursive in-use form (RECONSTRUCTION of the recursion).
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Lotters1998 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
    /// "batch" (default, LM on J1) or "recursive" (per pose: theta -= mu·r·dr/dtheta, 50 passes).
    enum class Mode { batch, recursive };
    Mode mode = Mode::batch;
    /// Step size of the recursive mode (default 1e-3, on parameters normalised by the start).
    double mu = 1e-3;
  };
  static const ParamTable<Params>& param_table();
  explicit Lotters1998(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
