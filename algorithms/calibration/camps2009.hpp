// camps2009 — Camps et al., "Numerical calibration for 3-axis accelerometers and magnetometers", IEEE EIT 2009.
// Built: h = T·K^-1 (v - b), T lower unit-diagonal, K diagonal, LM on J2 (thesis slide eq. 1);
// variant olivares2015 (the author's APA toolbox form, symmetric C with 1/s on the diagonal,
// residual as a norm).
#pragma once

#include "algorithms/calibration/norm_method.hpp"

namespace imubench {

struct Camps2009Params : calib::NormCommon {
  enum class Form { published, olivares2015 };
  Form form = Form::published;  ///< "published" (default: T·K^-1) or "olivares2015" (symmetric C, 1/s diagonal).
};

class Camps2009 final : public calib::NormCalibrator<Camps2009Params> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table();
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
