// gyro_integration — pure strapdown integration (docs/studies/orientation.md#gyro-integration).
// 1-D: θg(n) = θ0 + Σ_{i≤n} ω(i) dt(i) (rectangular), θ0 = θa(1) (init "acc") or the truth angle.
// 3-D: q ← q ⊗ exp(½ ω dt), q(0) = TRIAD of the first sample (init "acc") or the given initial
// attitude (init "truth": the caller passes it to reset()).
#pragma once

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

class GyroIntegration : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {
    enum class Init { acc, truth };
    /// "acc": initial attitude/angle from the first accelerometer (and magnetometer) sample (default);
    /// "truth": from the initial attitude passed to reset() (falls back to "acc" when none is given).
    Init init = Init::acc;
  };
  static const ParamTable<Params>& param_table();
  explicit GyroIntegration(const Params& p) : Filter3D(p), p_(p) {}
  /// An uncorrected integrator: the behavioural tests check its drift, not its convergence.
  static Descriptor describe() {
    Descriptor d;
    d.tests.converges = false;
    return d;
  }

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }
  double angle() const override { return deg2rad(angle_deg_); }

 private:
  Params p_;
  Quat q_ = Quat::Identity();
  double angle_deg_ = 0.0;
  bool started_ = false, have_initial_ = false;
  Quat initial_ = Quat::Identity();
};

}  // namespace imubench
