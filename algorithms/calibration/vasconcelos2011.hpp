// vasconcelos2011 — Vasconcelos et al., "Geometric approach to strapdown magnetometer calibration in sensor frame",
// IEEE TAES 47(2), 2011. Built: maximum likelihood with the unit directions m_k as unknowns (Ceres
// SphereManifold<3> per sample, DENSE_SCHUR), y_k = A·(ref·m_k) + b, A upper-triangular.
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Vasconcelos2011 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
    /// Largest number of samples fitted (subsampled evenly above it; default 5000).
    int max_samples = 5000;
  };
  static const ParamTable<Params>& param_table();
  explicit Vasconcelos2011(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
