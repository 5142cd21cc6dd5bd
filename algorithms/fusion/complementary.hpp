// complementary — complementary attitude filter (docs/studies/orientation.md#complementary-filter;
// the classic form, e.g. Higgins 1975, Euston et al. 2008): q⁻ = q ⊗ exp(½ ω dt), k = τ/(τ + dt);
// 9d: q = slerp(q⁻, q_triad, 1 − k) (TRIAD sign-aligned to q⁻); 6d: tilt-only correction, q⁻ rotated
// by the fraction 1 − k of the shortest rotation bringing R(q⁻)ᵀe_z onto â.
// The 1-D form θ ← k(θ + ω dt) + (1 − k)θa is what this filter's angle() gives for a pure pitch motion.
#pragma once

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

class Complementary : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {
    /// Time constant τ (s), default 1: the gyro is trusted below 1/(2πτ) Hz.
    double tau = 1.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Complementary(const Params& p) : Filter3D(p), p_(p) {}
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }

 private:
  Params p_;
  Quat q_ = Quat::Identity();
  bool started_ = false;
};

}  // namespace imubench
