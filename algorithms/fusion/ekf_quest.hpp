// ekf_quest — quaternion EKF whose measurement is the QUEST attitude
// (docs/studies/orientation.md#quaternion-ekf): z = QUEST quaternion sign-aligned with q⁻, H = I4,
// R = σ_obs² I4 (the INMED 2014 "EKF (QUEST)" row, Olivares et al.; QUEST after Shuster & Oh 1981).
// Defaults (σ_w, σ_obs) = (0.1, 0.01), INMED's start. In 6d mode (or without a field) the
// measurement is the predicted attitude with its tilt corrected to the accelerometer, so no heading
// is imposed (our choice; the sources are silent).
#pragma once

#include "algorithms/fusion/ekf_common.hpp"

namespace imubench {

class EkfQuest : public Filter3D {
 public:
  struct Params : EkfCommonParams {
    /// Gyro noise σ_w (rad/s), default 0.1 (INMED's start).
    double sigma_w = 0.1;
    /// Quaternion measurement noise σ_obs (dimensionless), default 0.01 (INMED's start).
    double sigma_obs = 0.01;
    /// QUEST accelerometer weight a1, default 0.3 (INMED start).
    double a1 = 0.3;
    /// QUEST magnetometer weight a2, default 0.9 (INMED start).
    double a2 = 0.9;
  };
  static const ParamTable<Params>& param_table();
  explicit EkfQuest(const Params& p) : Filter3D(p), p_(p), ekf_(p, EkfAttitude::Measurement::quest, p.a1, p.a2) {}

  void reset(double /*fs_hz*/, const Quat* initial) override { ekf_.reset(initial); }
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override {
    ekf_.update(gyr_b, acc_b, mag_or_null(mag_b), dt, {p_.sigma_w, p_.sigma_obs});
  }
  Quat q_eb() const override { return ekf_.q_eb(); }
  std::vector<SharedInput> shared_inputs() override { return {ekf_.quest_input(uses_mag())}; }
  EkfInternals internals() const { return {ekf_.p_trace()}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 private:
  Params p_;
  EkfAttitude ekf_;
};

}  // namespace imubench
