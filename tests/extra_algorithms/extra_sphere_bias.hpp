// extra_sphere_bias — an example calibrator added outside algorithms/ (the proof test): the offset
// b and one isotropic scale s of y = s·u + b from samples of a constant-norm field, by the linear
// least-squares sphere fit |y|² = 2 bᵀy + c (Gebre-Egziabher et al., J. Aerospace Eng. 19(2), 2006,
// its hard-iron-only case).
#pragma once

#include "algorithms/core/calibrator.hpp"
#include "algorithms/core/params.hpp"

namespace imubench {

class ExtraSphereBias final : public Calibrator {
 public:
  struct Params {
    /// Triad: "acc" (default) or "mag".
    std::string sensor = "acc";
  };
  static const ParamTable<Params>& param_table();
  explicit ExtraSphereBias(const Params& p) : p_(p) {}
  CalibResult calibrate(const CalibSession& session) const override;
  SensorKind sensor() const override { return sensor_kind_from(p_.sensor); }

 private:
  Params p_;
};

}  // namespace imubench
