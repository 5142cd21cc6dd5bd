// vqf — Laidig & Seel, "VQF: Highly accurate IMU orientation estimation with bias estimation and
// magnetic disturbance rejection", Information Fusion 91 (2023) 187–204. Our own implementation of
// the published algorithm (spec-orientation §3.12), full variant by default: gyro strapdown in an
// almost-inertial frame I, inclination correction from the accelerometer low-passed in I (2nd-order
// Butterworth, the only gain), heading offset δ from the magnetometer (first-order, τ_mag), gyro
// bias Kalman filter with rest and motion measurements, magnetic disturbance rejection.
// Output q_eb (ENU, body -> earth): 6d q_acc ⊗ q_gyr, 9d q_z(δ) ⊗ q_acc ⊗ q_gyr. motion_bias,
// rest_bias and mag_rejection all off is the paper's "basic" variant.
// Units: the Params keep the paper's units (deg/s, deg, m/s², s) so its defaults read as published;
// everything is converted to SI once in the constructor.
#pragma once

#include <array>

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

/// Second-order Butterworth low-pass (bilinear transform, cut-off f_c = √2/(2π τ)), vector of N,
/// that outputs the running mean during its first τ seconds and then starts from that mean's steady
/// state — so a filter with a long τ does not start from zero (Laidig & Seel 2023, §3).
template <int N>
class VqfLowPass {
 public:
  void configure(double tau_s, double ts_s);
  void reset();
  /// y = filtered x (x and y may alias).
  void step(const double* x, double* y);
  bool passthrough() const { return pass_; }

 private:
  double b0_ = 1, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;
  long n_init_ = 0;  ///< samples of the running-mean phase
  long n_ = 0;
  bool pass_ = true;
  std::array<double, N> z1_{}, z2_{}, sum_{};
};

class Vqf : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {
    /// Accelerometer low-pass time constant τ_acc (s), default 3 (paper): the trust in the acc.
    double tau_acc = 3.0;
    /// Heading-correction time constant τ_mag (s), default 9 (paper).
    double tau_mag = 9.0;
    /// Gyro bias estimation in motion from the inclination correction, default on (paper).
    bool motion_bias = true;
    /// Gyro bias estimation at rest, default on (paper).
    bool rest_bias = true;
    /// Magnetic disturbance detection and rejection, default on (paper).
    bool mag_rejection = true;
    /// Initial bias standard deviation (deg/s), default 0.5 (paper biasSigmaInit).
    double bias_sigma_init = 0.5;
    /// Time for the bias uncertainty to grow by 0.1·bias_sigma_init (s), default 100 (paper).
    double bias_forgetting_time = 100.0;
    /// Bound on |b̂_i| and on the measurement residual (deg/s), default 2 (paper).
    double bias_clip = 2.0;
    /// Steady-state bias sd in motion (deg/s), default 0.1 (paper biasSigmaMotion).
    double bias_sigma_motion = 0.1;
    /// Weight of the vertical (heading-axis) bias observation in motion, default 1e-4 (paper).
    double bias_vertical_forgetting_factor = 1e-4;
    /// Steady-state bias sd at rest (deg/s), default 0.03 (paper biasSigmaRest).
    double bias_sigma_rest = 0.03;
    /// Time of quiet signals before rest is declared (s), default 1.5 (paper restMinT).
    double rest_min_t = 1.5;
    /// Low-pass time constant of the rest detector (s), default 0.5 (paper restFilterTau).
    double rest_filter_tau = 0.5;
    /// Rest threshold on |ω − ω_lp| (deg/s), default 2 (paper restThGyr).
    double rest_th_gyr = 2.0;
    /// Rest threshold on |a − a_lp| (m/s²), default 0.5 (paper restThAcc).
    double rest_th_acc = 0.5;
    /// Low-pass time constant of the field norm/dip (s), default 0.05 (paper magCurrentTau).
    double mag_current_tau = 0.05;
    /// Time constant of the reference norm/dip update (s), default 20 (paper magRefTau).
    double mag_ref_tau = 20.0;
    /// Relative norm threshold of an undisturbed field, default 0.1 (paper magNormTh).
    double mag_norm_th = 0.1;
    /// Dip-angle threshold of an undisturbed field (deg), default 10 (paper magDipTh).
    double mag_dip_th = 10.0;
    /// Time of a consistent new field (in motion) before it becomes the reference (s), default 20.
    double mag_new_time = 20.0;
    /// As mag_new_time for the very first reference (s), default 5 (paper magNewFirstTime).
    double mag_new_first_time = 5.0;
    /// Minimum low-passed gyro rate for the new-field timer to run (deg/s), default 20 (paper).
    double mag_new_min_gyr = 20.0;
    /// Undisturbed time before the field is trusted again (s), default 0.5 (paper).
    double mag_min_undisturbed_time = 0.5;
    /// Longest rejection of a disturbed field before it is used with reduced gain (s), default 60.
    double mag_max_rejection_time = 60.0;
    /// Gain divisor after mag_max_rejection_time; also the recovery rate of the rejection timer, default 2.
    double mag_rejection_factor = 2.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Vqf(const Params& p);

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return out_; }
  Diagnostics diagnostics() const override;

  /// Current gyro bias estimate b̂ (rad/s, body axes).
  Vec3 bias() const { return bias_; }
  /// Standard deviation of the bias estimate (rad/s, the largest diagonal element of P).
  double bias_sigma() const;
  bool rest_detected() const { return rest_; }
  bool mag_disturbed() const { return mag_dist_; }
  /// Heading offset δ (rad).
  double heading_offset() const { return delta_; }

 private:
  void configure(double ts);
  void update_gyr(const Vec3& g, double dt);
  void update_acc(const Vec3& a);
  void update_mag(const Vec3& m);
  Quat quat6d() const { return q_acc_ * q_gyr_; }

  Params p_;
  // Constants in SI, derived from p_ (and the sample time for the filter coefficients).
  double ts_ = 0.0, inv_ts_ = 0.0;
  double bias_clip_, rest_th_gyr2_, rest_th_acc2_, mag_dip_th_, mag_new_min_gyr_;
  double k_mag_ = 0.0, k_mag_ref_ = 0.0;
  double bias_p0_ = 0.0, bias_v_ = 0.0, w_motion_ = 0.0, w_vertical_ = 0.0, w_rest_ = 0.0;

  bool started_ = false;
  Quat q_gyr_ = Quat::Identity(), q_acc_ = Quat::Identity(), out_ = Quat::Identity();
  double delta_ = 0.0;
  VqfLowPass<3> acc_lp_;        // a_I, tau_acc
  // Bias Kalman filter.
  Vec3 bias_ = Vec3::Zero();
  Mat3 P_ = Mat3::Zero();
  VqfLowPass<9> r_lp_;          // R(q6d), tau_acc
  VqfLowPass<2> rb_lp_;         // (R b̂)_xy, tau_acc
  // Rest detection.
  VqfLowPass<3> rest_gyr_lp_, rest_acc_lp_;
  Vec3 rest_gyr_last_ = Vec3::Zero();
  double rest_t_ = 0.0;
  bool rest_ = false;
  // Magnetometer: heading start-up and disturbance state.
  double k_mag_init_ = 1.0;
  VqfLowPass<2> mag_nd_lp_;     // (norm, dip)
  double ref_norm_ = 0.0, ref_dip_ = 0.0, cand_norm_ = -1.0, cand_dip_ = 0.0;
  double undist_t_ = 0.0, cand_t_ = 0.0, reject_t_ = 0.0;
  bool mag_dist_ = true;
};

}  // namespace imubench
