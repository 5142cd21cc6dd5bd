// twostep2002 — Alonso & Shuster, "TWOSTEP: a fast robust algorithm for attitude-independent magnetometer-bias
// determination" / "Complete linear attitude-independent magnetometer calibration", J. Astronaut.
// Sci. 50, 2002. Built: a centred linear step for (E, e), D from I + E = (I + D)², then LM on J2
// (u = (I + D)(y - b), D symmetric); variant bias_only (D = 0, 3 parameters, the paper's step 1 as
// printed). RECONSTRUCTION of the full step 1 for a constant reference norm (the paper's field
// magnitude varies along an orbit): the centred equation is solved as a homogeneous problem in
// P = I + E and the scale taken from the uncentred mean (see the .cpp for why).
#pragma once

#include "algorithms/calibration/norm_method.hpp"

namespace imubench {

struct Twostep2002Params : calib::NormCommon {
  enum class Variant { full, bias_only };
  Variant variant = Variant::full;  ///< "full" (default, D symmetric + b) or "bias_only" (D = 0, the original TWOSTEP).
};

class Twostep2002 final : public calib::NormCalibrator<Twostep2002Params> {
 public:
  using NormCalibrator::NormCalibrator;
  static const ParamTable<Params>& param_table();
  CalibResult calibrate(const CalibSession& session) const override;
};

}  // namespace imubench
