// fusion_ahrs — x-io Technologies' revised AHRS, the `FusionAhrs` of their Fusion library (C, MIT;
// xioTechnologies/Fusion, Fusion/FusionAhrs.c, the version whose settings hold `sampleRate`):
// Madgwick's complementary form of the 2020 paper (S. O. H. Madgwick, S. Wilson, R. Turk,
// J. Burridge, C. Kapatos, R. Vaidyanathan, "An Extended Complementary Filter for Full-Body MARG
// Orientation Estimation", IEEE/ASME Trans. Mechatronics 25(4), 2020), written from the library's
// description (docs/orientation-references.md) and regression-tested against its outputs on BROAD
// (tests/fusion/test_fusion_ahrs_reference_data.cpp).
//
// Native frame NWU (output q_ENU = q_z(+90°) ⊗ q_NWU, as madgwick), single precision throughout as
// the library, gyro in deg/s and acc in g inside (converted from SI with g = 9.81 m/s², the unit the
// BROAD reference was fed with). Per sample, with ĝ = R(q)ᵀ e_z (up) and ŵ = R(q)ᵀ e_y (west):
//   acc feedback  e_a = â × ĝ,  mag feedback  e_m = normalise(ĝ × m) × ŵ  (each normalised when
//   its angle exceeds 90°, so |e| = sin of the angle up to 90° and 1 beyond),
//   q ← normalise(q + ½ q ⊗ (ω + k (e_a + e_m)) Ts),
// with k ramped down linearly from 10 to `gain` over the first 3 s (start-up). A sensor whose
// feedback angle exceeds its rejection threshold is ignored, except during start-up and except
// when it has been rejected for longer than the recovery period (a counter +1 per rejected, −9 per
// accepted sample, clamped to [0, period]); recovery_trigger_period = 0 (the library's default)
// or gain = 0 switches rejection off. A rate beyond gyroscope_range restarts the ramp from the
// current attitude. 6d: no magnetometer, heading held at 0 during start-up.
// inverse_sqrt = "approximate" (the library's default: a bit-level estimate and one Newton step,
// relative error below 6.6e-4) or "exact" (1/√x, the library's FUSION_USE_NORMAL_SQRT). q_eb() is the
// state normalised in double (the approximate normalisation leaves |q| up to a few 1e-4 off 1).
#pragma once

#include "algorithms/fusion/filter3d_common.hpp"

namespace imubench {

class FusionAhrs : public Filter3D {
 public:
  struct Params : Filter3DCommonParams {
    /// Gain k after start-up (the library's default 0.5).
    double gain = 0.5;
    /// Gyroscope range (deg/s): a rate beyond 0.98 of it restarts the start-up ramp; 0 = off (default).
    double gyroscope_range = 0.0;
    /// Angle between measured and estimated gravity beyond which the accelerometer is ignored (deg),
    /// default 90; 0 = never ignored.
    double acceleration_rejection = 90.0;
    /// As acceleration_rejection for the magnetometer's horizontal direction (deg), default 90.
    double magnetic_rejection = 90.0;
    /// Longest rejection before the sensor is used again anyway (s; the library counts samples,
    /// round(period·fs)); default 0 = rejection off (the library's default).
    double recovery_trigger_period = 0.0;
    enum class InverseSqrt { approximate, exact };
    /// "approximate" (default, the library's fast inverse square root) or "exact".
    InverseSqrt inverse_sqrt = InverseSqrt::approximate;
  };
  static const ParamTable<Params>& param_table();
  explicit FusionAhrs(const Params& p);
  static Descriptor describe();

  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  Quat q_eb() const override;

  /// After the last sample: the library's flags (FusionAhrsFlags) as bools, its internal states
  /// (FusionAhrsInternalStates, without the recovery-trigger fractions) as numbers, and the gain.
  struct Internals {
    double ramped_gain = 0.0;             ///< the gain k in use (10 at start, ramped down to `gain`)
    bool startup = false;                 ///< the start-up ramp is running (flag; the library's initialising)
    bool angular_rate_recovery = false;   ///< the ramp was restarted by a rate beyond gyroscope_range (flag)
    double acceleration_error_deg = 0.0;  ///< angle between measured and estimated gravity (deg, 90 beyond 90)
    bool accelerometer_ignored = false;   ///< the accelerometer's feedback was rejected
    bool acceleration_recovery = false;   ///< rejected longer than the recovery period: used anyway (flag)
    double magnetic_error_deg = 0.0;      ///< as acceleration_error_deg for the field's horizontal direction
    bool magnetometer_ignored = false;    ///< the magnetometer's feedback was rejected
    bool magnetic_recovery = false;       ///< as acceleration_recovery for the magnetometer (flag)
    template <class F>
    void each(F&& f) const {
      f("ramped_gain", ramped_gain), f("startup", startup), f("angular_rate_recovery", angular_rate_recovery);
      f("acceleration_error_deg", acceleration_error_deg), f("accelerometer_ignored", accelerometer_ignored);
      f("acceleration_recovery", acceleration_recovery), f("magnetic_error_deg", magnetic_error_deg);
      f("magnetometer_ignored", magnetometer_ignored), f("magnetic_recovery", magnetic_recovery);
    }
  };
  Internals internals() const;
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 protected:
  /// The batch form: the same steps without the virtual calls (bitwise the streaming numbers).
  FilterOutput run_batch(const ImuSeries& series, bool with_q, bool with_angle) override;

 private:
  /// Per-sensor rejection state (the library's trigger and timeout counters, in samples).
  struct Rejection {
    int trigger = 0, timeout = 0;
    bool ignored = false;
    float half_feedback[3] = {0, 0, 0};  ///< the last feedback, ½ e (for internals())
  };
  /// What a run does not change (from the params and the sample rate).
  struct Settings {
    float gain = 0.5f, gyr_range_dps = 0.0f, acc_threshold = 0.0f, mag_threshold = 0.0f;
    int recovery_period = 0;  ///< samples
    float ts = 0.0f;          ///< sample period (s), 0 = each update's dt
    float ramp_step = 0.0f;   ///< gain decrease per second during start-up
  };
  /// What the library's FusionAhrs remembers between samples.
  struct State {
    float q[4] = {1, 0, 0, 0};  ///< q_NWU [w x y z]
    float ramped_gain = 10.0f;
    bool startup = true, angular_rate_recovery = false;
    Rejection acc, mag;
  };
  void configure(double fs_hz);
  /// The library's restart keeping the attitude: the start-up ramp again, the counters cleared.
  static State restarted(const State& s, const Settings& c);
  /// One sample (inputs SI); mag == nullptr: no magnetometer feedback (and the 6D heading hold).
  template <bool Approx>
  static void step(State& s, const Settings& c, bool six_d, const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt);
  template <bool Approx>
  void run_loop(const ImuSeries& series, bool mag, bool with_q, bool with_angle, FilterOutput& out);
  friend struct FusionAhrsLoops;  // run_loop built for each x86-64 level (fusion_ahrs.cpp)

  Params p_;
  Settings c_;
  State s_;
};

}  // namespace imubench
