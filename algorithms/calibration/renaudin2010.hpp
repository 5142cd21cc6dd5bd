// renaudin2010 — Renaudin, Afzal & Lachapelle, "Complete triaxis magnetometer calibration in the magnetic
// domain", J. Sensors 2010. Built: the adjusted least squares (consistent under isotropic Gaussian
// noise) — DᵀD from Hermite-corrected monomial moments — then bonnet2009's eigen-solve and extraction.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Renaudin2010 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
    /// Noise variance per axis of the fitted points (raw units²); < 0 (default): estimated from
    /// the session's static poses (mean per-axis variance, divided by the pose count for pose means).
    double noise_var = -1.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Renaudin2010(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
