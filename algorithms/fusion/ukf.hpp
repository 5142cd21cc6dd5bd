// ukf — error-state unscented Kalman filter on the attitude (docs/studies/orientation.md#ukf),
// after the unscented quaternion estimators of Crassidis & Markley, "Unscented filtering for
// spacecraft attitude estimation", J. Guid. Control Dyn. 26(4) 2003 (error parameters on a nominal
// quaternion), here without their bias states, with the scaled unscented transform of Julier 2002
// and van der Merwe's weights. Nominal q (q_eb, ENU), error rotation vector δθ (3), P (3×3).
// Sigma points δθ_i = 0, ±columns of chol((n+λ)P); q_i = q ⊗ exp(δθ_i); each propagated with the
// gyro (in error coordinates, exactly: the right-multiplied gyro step rotates the error vectors by
// R(dq)ᵀ), mean by averaging the error rotations (one pass suffices, not an iterated mean);
// measurement as `ekf`: z = [â; m̂] (6d: â), h(q) = [R(q)ᵀe_z; R(q)ᵀm_e], m_e from the dip
// (docs/studies/orientation.md#triad-and-quest), R = σ_obs² I. Q = σ_w² dt² I3. Variant built
// (RECONSTRUCTION where the sources are silent): fresh sigma points are drawn from the predicted P
// for the measurement step, and δθ is folded into q after each update (P is not rotated by the
// reset, a second-order effect at these step sizes).
#pragma once

#include <Eigen/Core>

#include "algorithms/fusion/ekf_common.hpp"

namespace imubench {

class Ukf : public Filter3D {
 public:
  struct Params : EkfCommonParams {
    /// Gyro noise σ_w (rad/s), default 0.02 (docs/studies/orientation.md#ukf).
    double sigma_w = 0.02;
    /// Unit-vector measurement noise σ_obs (dimensionless), default 0.01. RECONSTRUCTION: σ_obs =
    /// 0.1 gives a correction time constant σ_obs/σ_w = 5 s, which leaves ≈ 4 deg of inclination
    /// error under a 0.5 deg/s gyro bias (the static scenario of
    /// docs/studies/orientation.md#tests); 0.01 is ekf's value.
    double sigma_obs = 0.01;
    /// Sigma-point spread α of the scaled transform, default 1e-3 (Julier's scaled transform).
    double alpha = 1e-3;
    /// Prior-distribution factor β, default 2 (the Gaussian optimum).
    double beta = 2.0;
    /// Secondary scaling κ, default 0.
    double kappa = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Ukf(const Params& p);

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return q_; }
  EkfInternals internals() const { return {P_.trace()}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

  /// Unscented cross-covariance Pxz and measurement covariance Pzz (without R) of h around q with
  /// error covariance P; m_e == nullptr for the acc-only (6d) model. Exposed so tests can compare
  /// the implied linearisation Pxzᵀ P⁻¹ with the Jacobian of h.
  struct Moments {
    Eigen::Matrix<double, 6, 1> z_mean;
    Eigen::Matrix<double, 3, 6> Pxz;
    Eigen::Matrix<double, 6, 6> Pzz;
    int dim;
  };
  Moments measurement_moments(const Quat& q, const Eigen::Matrix3d& P, const Vec3* m_e) const;
  /// h(q) = [R(q)ᵀ e_z; R(q)ᵀ m_e] (only the first 3 rows when m_e == nullptr).
  static Eigen::Matrix<double, 6, 1> measure(const Quat& q, const Vec3* m_e);

 private:
  /// Columns ±√((n+λ)P): the 6 non-central sigma offsets.
  Eigen::Matrix<double, 3, 6> sigma_offsets(const Eigen::Matrix3d& P) const;
  void predict(const Vec3& gyr_b, double dt);

  Params p_;
  double wm0_, wc0_, wi_, spread_;
  DipReference dip_;
  bool started_ = false;
  Quat q_ = Quat::Identity();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity();
};

}  // namespace imubench
