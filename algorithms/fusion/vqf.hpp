// vqf — Laidig & Seel, "VQF: Highly accurate IMU orientation estimation with bias estimation and
// magnetic disturbance rejection", Information Fusion 91 (2023) 187–204, the full variant, written
// to behave as the authors' C++ library (dlaidig/vqf, vqf/cpp/vqf.{hpp,cpp}) does: gyro strapdown
// in an almost-inertial frame I, inclination correction from the accelerometer low-passed in I
// (2nd-order Butterworth, the only gain), heading offset δ from the magnetometer (first-order,
// τ_mag), gyro bias Kalman filter with rest and motion measurements, magnetic disturbance rejection.
// Regression: tests/fusion/test_vqf_reference_data.cpp, per sample against the authors' outputs on BROAD.
//
// Shaped as the authors' library: Params (the paper's units, so its defaults read as published) →
// VqfCoefficients (SI, from the params and the sample time) → VqfState (reset / get / set), with a
// batch run beside the streaming update. One sample time for gyr, acc and mag (our series share a
// clock; the authors allow three). The same filter up to rounding: the bias covariance in (rad/s)²
// (the authors: (0.01 °/s)²), its update as three scalar updates instead of a 3 × 3 inverse, the
// strapdown step's cos/sin by their Taylor series for small steps (docs/orientation-references.md).
//
// form = "authors" (default) is the library. form = "early_rejection" is this project's earlier
// VQF, kept as a named variant because it scores better on BROAD (docs/orientation-references.md):
// the magnetic rejection timer starts at 0 instead of mag_max_rejection_time, so a field judged
// disturbed before a reference is accepted is ignored for up to that time instead of used at half
// gain; and the bias process noise is (0.1·bias_sigma_init)² Ts/T_f instead of (0.1 °/s)² Ts/T_f
// (4× smaller at the defaults). motion_bias, rest_bias and mag_rejection all off is the paper's
// "basic" variant.
// Output q_eb (ENU, body → earth): 6d q_acc ⊗ q_gyr, 9d q_z(δ) ⊗ q_acc ⊗ q_gyr.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

/// Coefficients of the second-order Butterworth low-pass of time constant τ (cut-off
/// f_c = √2/(2π τ), bilinear transform with prewarping), direct form II transposed, a0 = 1.
/// τ ≤ 0: no filtering (pass).
struct VqfLowPassCoeffs {
  double b[3] = {1.0, 0.0, 0.0};
  double a[2] = {0.0, 0.0};
  double tau_s = 0.0, ts_s = 0.0;
  bool pass = true;
  static VqfLowPassCoeffs make(double tau_s, double ts_s);
};

/// State of the low-pass over N channels. For its first τ seconds it outputs the running mean and
/// then starts from that mean's steady state, so a long τ does not start from zero (the paper, §3).
template <int N>
struct VqfLowPassState {
  std::array<std::array<double, 2>, N> z{};  ///< direct form II transposed states per channel
  std::array<double, N> sum{};               ///< running-mean phase: sum of the inputs
  long count = 0;                            ///< samples of the running-mean phase so far
  bool averaging = true;                     ///< still in the running-mean phase
  /// y = filtered x (x and y may alias).
  [[gnu::always_inline]] void step(const VqfLowPassCoeffs& c, const double* x, double* y) {
    if (c.pass) {
      for (int i = 0; i < N; ++i) y[i] = x[i];
      return;
    }
    if (averaging) {
      ++count;
      for (int i = 0; i < N; ++i) {
        sum[i] += x[i];
        y[i] = sum[i] / static_cast<double>(count);
      }
      // After τ seconds: the states of the steady response to a constant input equal to the mean
      // (y = x = m: z0 = m (1 − b0), z1 = m (b2 − a2)).
      if (static_cast<double>(count) * c.ts_s >= c.tau_s) {
        averaging = false;
        for (int i = 0; i < N; ++i) z[i] = {y[i] * (1.0 - c.b[0]), y[i] * (c.b[2] - c.a[1])};
      }
      return;
    }
    for (int i = 0; i < N; ++i) {
      const double xi = x[i];
      const double yi = c.b[0] * xi + z[i][0];
      z[i][0] = c.b[1] * xi - c.a[0] * yi + z[i][1];
      z[i][1] = c.b[2] * xi - c.a[1] * yi;
      y[i] = yi;
    }
  }
};

struct VqfParams : Filter3DCommonParams {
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
  /// Time for the bias variance to grow from 0 to (0.1 °/s)² (s), default 100 (paper).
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
  /// Low-pass time constant of the field norm/dip (s), default 0.05 (paper magCurrentTau; 0: none).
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
  enum class Form { authors, early_rejection };
  /// "authors" (default: the library) or "early_rejection" (the earlier form; see the file comment).
  Form form = Form::authors;
};

/// Coefficients derived once from the params and the sample time (SI; the authors' VQFCoefficients).
struct VqfCoefficients {
  double ts = 0.0;  ///< sample time (s)
  VqfLowPassCoeffs acc_lp, rest_gyr_lp, rest_acc_lp, mag_norm_dip_lp;
  double k_mag = 0.0, k_mag_ref = 0.0;  ///< first-order gains 1 − exp(−Ts/τ)
  /// Bias filter: initial variance, process noise per sample, measurement noise in motion (horizontal,
  /// vertical) and at rest, all (rad/s)². W is chosen so that the steady-state variance under the
  /// process noise V is σ² (scalar Riccati: W = σ⁴/V + σ²).
  double bias_p0 = 0.0, bias_v = 0.0, bias_motion_w = 0.0, bias_vertical_w = 0.0, bias_rest_w = 0.0;
  double bias_clip = 0.0;        ///< rad/s
  double rest_th_gyr = 0.0;      ///< rad/s
  double rest_th_acc = 0.0;      ///< m/s²
  double mag_dip_th = 0.0;       ///< rad
  double mag_new_min_gyr = 0.0;  ///< rad/s
  double mag_reject_t0 = 0.0;    ///< initial rejection timer (s): mag_max_rejection_time (authors) or 0
  static VqfCoefficients make(const VqfParams& p, double ts);
};

/// Everything VQF remembers between samples (as the authors' VQFState; SI units).
struct VqfState {
  Quat gyr_quat = Quat::Identity();  ///< q_gyr: strapdown, body → I
  Quat acc_quat = Quat::Identity();  ///< q_acc: inclination correction, I → E'
  double delta = 0.0;                ///< heading offset δ (rad), E' → E
  bool rest_detected = false;
  bool mag_dist_detected = true;
  Vec3 last_acc_lp = Vec3::Zero();  ///< low-passed specific force in I (m/s²)
  VqfLowPassState<3> acc_lp;
  double k_mag_init = 1.0;            ///< start-up heading gain 1/n, 0 once t > τ_mag
  Vec3 bias = Vec3::Zero();           ///< gyro bias estimate b̂ (rad/s)
  Mat3 bias_p = Mat3::Zero();         ///< its covariance ((rad/s)²)
  VqfLowPassState<9> motion_r_lp;     ///< R(q6d), column-major, τ_acc
  VqfLowPassState<2> motion_bias_lp;  ///< (R b̂)_xy, τ_acc
  double rest_t = 0.0;                ///< time the rest conditions have held (s)
  Vec3 rest_last_gyr_lp = Vec3::Zero();
  VqfLowPassState<3> rest_gyr_lp;
  Vec3 rest_last_acc_lp = Vec3::Zero();
  VqfLowPassState<3> rest_acc_lp;
  double mag_ref_norm = 0.0, mag_ref_dip = 0.0;  ///< accepted field: norm (µT), dip (rad)
  double mag_undisturbed_t = 0.0;
  double mag_reject_t = 0.0;
  double mag_candidate_norm = -1.0, mag_candidate_dip = 0.0, mag_candidate_t = 0.0;
  VqfLowPassState<2> mag_norm_dip_lp;  ///< (norm, dip), τ = mag_current_tau

  /// The state after reset: identity attitude, zero bias with variance c.bias_p0 on the diagonal,
  /// the rejection timer at c.mag_reject_t0.
  static VqfState initial(const VqfCoefficients& c);
};

/// The inclination pass of a 9D run: the gyr and acc steps of every sample, which read no heading
/// state (δ and the magnetometer fields of VqfState). Parameter sets that differ only in the heading
/// parameters (tau_mag, mag_*) therefore share it: Vqf::shared_inputs() hands it to the engine,
/// which computes it once per series and key, and each run then does only its heading steps.
struct VqfInclinationPass {
  std::vector<Quat> q6;           ///< quat_6d() after each sample's gyr and acc steps
  std::vector<Vec3> rest_gyr_lp;  ///< state().rest_last_gyr_lp then (the new-field timer reads it)
  VqfState last;                  ///< the state after the last sample (its heading fields unused)
};

class Vqf : public Filter3D {
 public:
  using Params = VqfParams;
  static const ParamTable<Params>& param_table();
  explicit Vqf(const Params& p);
  static Descriptor describe();

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override { return out_; }

  /// The authors' observable state after the last sample (SI; the name/value view in deg and deg/s).
  struct Internals {
    Vec3 bias = Vec3::Zero();     ///< gyro bias estimate b̂ (rad/s, body axes)
    double bias_sigma = 0.0;      ///< its standard deviation (rad/s; see bias_sigma())
    bool rest = false;            ///< rest detected
    bool mag_disturbed = false;   ///< magnetic disturbance detected
    double heading_offset = 0.0;  ///< heading offset δ (rad)
    bool operator==(const Internals&) const = default;
    template <class F>
    void each(F&& f) const {
      f("bias_x_dps", rad2deg(bias.x())), f("bias_y_dps", rad2deg(bias.y())), f("bias_z_dps", rad2deg(bias.z()));
      f("bias_sigma_dps", rad2deg(bias_sigma)), f("rest", rest), f("mag_disturbed", mag_disturbed);
      f("heading_offset_deg", rad2deg(heading_offset));
    }
  };
  Internals internals() const { return {bias(), bias_sigma(), rest_detected(), mag_disturbed(), heading_offset()}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }
  /// 9D: the inclination pass (VqfInclinationPass), keyed by every parameter but the heading ones.
  std::vector<SharedInput> shared_inputs() override;

  /// The three steps of one sample, as the authors' updateGyr / updateAcc / updateMag (SI inputs).
  void update_gyr(const Vec3& gyr_b);
  void update_acc(const Vec3& acc_b);
  void update_mag(const Vec3& mag_b);
  /// q_acc ⊗ q_gyr and q_z(δ) ⊗ q_acc ⊗ q_gyr (not renormalised, as the library).
  Quat quat_6d() const { return state_.acc_quat * state_.gyr_quat; }
  Quat quat_9d() const { return with_heading(quat_6d()); }
  /// q_z(δ) ⊗ q6: the heading offset applied to a 6D attitude.
  Quat with_heading(const Quat& q6) const {
    const double h = 0.5 * state_.delta;
    return Quat(std::cos(h), 0.0, 0.0, std::sin(h)) * q6;
  }

  const Params& params() const { return p_; }
  const VqfCoefficients& coefficients() const { return c_; }
  const VqfState& state() const { return state_; }
  /// Continues from s (q_eb() then equals the saved run's output up to its sign).
  void set_state(const VqfState& s);
  /// The initial state for the current coefficients (attitude identity).
  void reset_state();

  /// Current gyro bias estimate b̂ (rad/s, body axes).
  Vec3 bias() const { return state_.bias; }
  /// Standard deviation of the bias estimate (rad/s): the square root of the largest absolute row
  /// sum of P (a Gershgorin bound on its largest eigenvalue), at most bias_sigma_init (as the library).
  double bias_sigma() const;
  bool rest_detected() const { return state_.rest_detected; }
  bool mag_disturbed() const { return state_.mag_dist_detected; }
  /// Heading offset δ (rad).
  double heading_offset() const { return state_.delta; }

 protected:
  /// The batch form: the same steps without the virtual calls (bitwise the streaming numbers).
  FilterOutput run_batch(const ImuSeries& series, bool with_q, bool with_angle) override;

 private:
  void configure(double ts);
  // The bodies of update_gyr / update_acc / update_mag / update, inlined into the batch loop.
  void gyr_step(const Vec3& gyr_b);
  void acc_step(const Vec3& acc_b);
  void mag_step(const Vec3& mag_b, const Quat& q6, const Vec3& rest_gyr_lp);
  /// No sampling rate was told: the coefficients follow the first sample interval.
  void configure_from(double dt);
  void step(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt);
  /// q_eb() from q6 = quat_6d(): 9d quat_9d(), sign-aligned with the previous output.
  Quat output(const Quat& q6) const;
  void run_loop(const ImuSeries& series, bool with_q, bool with_angle, FilterOutput& out);
  VqfInclinationPass inclination_pass(const ImuSeries& series);
  /// run_loop's numbers from a shared inclination pass: only the heading steps and the outputs.
  void heading_loop(const ImuSeries& series, const VqfInclinationPass& pass, bool with_q, bool with_angle, FilterOutput& out);
  friend struct VqfLoops;  // run_loop built for each x86-64 level (vqf.cpp)

  Params p_;
  VqfCoefficients c_;
  VqfState state_;
  bool configured_ = false;
  Quat out_ = Quat::Identity();
  std::shared_ptr<const VqfInclinationPass> preset_pass_;  ///< the next run's, from shared_inputs()
};

}  // namespace imubench
