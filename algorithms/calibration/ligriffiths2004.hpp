// ligriffiths2004 — Li & Griffiths, "Least squares ellipsoid specific fitting", GMP 2004. Built: the quadric fit with
// the ellipsoid constraint 4J - I² = 1 (largest generalised eigenvalue), symmetric extraction; also
// the common initial guess of every iterative method (spec §3).
#pragma once

#include <string>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class Ligriffiths2004 final : public Calibrator {
 public:
  struct Params : calib::NormCommon {
  };
  static const ParamTable<Params>& param_table();
  explicit Ligriffiths2004(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return calib::norm_sensor(p_); }

 private:
  Params p_;
};

}  // namespace imubench
