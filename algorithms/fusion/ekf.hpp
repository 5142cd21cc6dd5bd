// ekf — quaternion extended Kalman filter on the gyro with the accelerometer and magnetometer unit
// vectors as measurements (docs/studies/orientation.md#quaternion-ekf; the INMED 2014 "EKF" row,
// Olivares et al., "Using frequency analysis to improve the precision of human body posture
// algorithms", after the quaternion EKFs of Sabatini, IEEE TBME 53(7) 2006, without his
// bias/disturbance states). State q, exact gyro propagation, h(q) = [R(q)ᵀe_z; R(q)ᵀm_e] with
// analytic Jacobian, R = σ_obs² I. RECONSTRUCTION of the defaults: INMED's optimiser start is (σ_w,
// σ_obs) = (0.02, 100); at σ_obs/σ_w = 5000 the correction time constant is ~10⁴ s (gyro
// integration), so the defaults here are a working filter (0.02, 0.01) and INMED's start belongs in
// the tuning config.
#pragma once

#include "algorithms/fusion/ekf_common.hpp"
#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

class Ekf : public Filter3D {
 public:
  struct Params : EkfCommonParams {
    /// Gyro noise σ_w (rad/s), default 0.02 (INMED's start).
    double sigma_w = 0.02;
    /// Unit-vector measurement noise σ_obs (dimensionless), default 0.01; INMED's start is 100.
    double sigma_obs = 0.01;
  };
  static const ParamTable<Params>& param_table();
  explicit Ekf(const Params& p);

  void reset(double /*fs_hz*/, const Quat* initial) override { ekf_.reset(initial); }
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override {
    ekf_.update(gyr_b, acc_b, mag_or_null(mag_b), dt, {p_.sigma_w, p_.sigma_obs});
  }
  Quat q_eb() const override { return ekf_.q_eb(); }
  EkfInternals internals() const { return {ekf_.p_trace()}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 private:
  Params p_;
  EkfAttitude ekf_;
};

}  // namespace imubench
