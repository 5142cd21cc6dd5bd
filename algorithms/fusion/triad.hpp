// triad — single-frame TRIAD attitude (Black 1964; Shuster & Oh 1981),
// docs/studies/orientation.md#triad-and-quest: up = â, east = normalise(m̂ × up), north = up ×
// east; R_eb has rows eastᵀ, northᵀ, upᵀ (ENU). 6d (or no magnetometer): zero heading. Outputs are
// sign-aligned with the previous sample.
#pragma once

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

class Triad : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {};
  static const ParamTable<Params>& param_table();
  explicit Triad(const Params& p) : Filter3D(p) {}
  void reset(double /*fs_hz*/, const Quat* initial) override { q_ = initial ? initial->normalized() : Quat::Identity(); }
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }

 private:
  Quat q_ = Quat::Identity();
};

}  // namespace imubench
