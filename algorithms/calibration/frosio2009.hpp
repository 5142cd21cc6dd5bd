// frosio2009 — Frosio, Pedersini & Borghese, "Autocalibration of MEMS accelerometers", IEEE TIM 58(6), 2009.
// Built: J2 on >= 9 static pose means with 9 parameters (symmetric C, b) and the noise-bias
// correction tr(CΣCᵀ)/n_p (RECONSTRUCTION of the correction,
// docs/studies/calibration.md#reconstructions-and-decisions).
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Frosio2009 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
    /// Noise-bias correction tr(C Σ_p Cᵀ)/n_p of each pose mean (default true).
    bool noise_correction = true;
  };
  static const ParamTable<Params>& param_table();
  explicit Frosio2009(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
