// kf — 1-D limb-angle Kalman filter (docs/studies/orientation.md#kalman-filter), after Olivares et
// al., "Using frequency analysis to improve the precision of human body posture algorithms", INMED
// 2014 (scaled form) and the MST 2011 driver (absolute form). State [θ, b] (deg, deg/s),
// measurement θa = accelerometer projection angle. The parameterisations:
//   form = "scaled" (default): R = α var(z), Q = β diag(var(ω), var(z)) with record variances;
//   form = "absolute": R = sz, Q = diag(var_angle, var_bias);
//   form = "inmed2014": the INMED 2014 author's fusionKF as his published scripts run it (wagLibrary.m):
//     the scaled noise with the record's sample variances (÷ (n − 1), MATLAB's var), x0 = 0 and
//     P0 = I in radians (= (180/π)² I here, in degrees: the result depends on α and β separately,
//     not only on α/β), and α, β any real, zero and negative included, as his unconstrained search
//     leaves them (the options init, variance and causal_s do not apply).
// Unit exception: computes in deg and deg/s (its parameters were defined so); inputs/outputs SI.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/core/params.hpp"
#include "algorithms/fusion/angle_kalman.hpp"
#include "algorithms/fusion/limb_common.hpp"

namespace imubench {

/// Options shared by every kf-family filter.
struct KfCommonParams {
  enum class Form { scaled, absolute, inmed2014 };
  enum class Init { first, zero };
  enum class Variance { record, causal };
  /// "scaled" (R = α var(z), Q = β diag(var ω, var z); INMED 2014 / 2013 code), "absolute" (MST 2011)
  /// or "inmed2014" (the author's scripts exactly; see the file comment).
  Form form = Form::scaled;
  /// Scaled form: measurement-noise scale α (dimensionless, > 0; any real in form inmed2014), default
  /// 50; thesis: tuned, β = 1.
  double alpha = 50.0;
  /// Scaled form: process-noise scale β (dimensionless, > 0; any real in form inmed2014), default 1
  /// (the thesis's one-parameter KF).
  double beta = 1.0;
  /// Absolute form: measurement variance σ_z² (deg²), default 0.3 (MST 2011 grid 0.3:0.5:2).
  double sz = 0.3;
  /// Absolute form: angle process variance q_θ (deg²), default 0.1 (MST grid 0.1:0.1:0.4).
  double var_angle = 0.1;
  /// Absolute form: bias process variance q_b ((deg/s)²), default 0.005 (MST grid 0.005:0.005:0.02).
  double var_bias = 0.005;
  /// "first": θ0 = z(1), b0 = 0 (default); "zero": x0 = 0 (the 2015 code). P0 = I either way.
  Init init = Init::first;
  /// Joseph-form covariance update (numerically safer); default false (P⁻ − K S Kᵀ).
  bool joseph = false;
  /// "record": population variances over the whole input record (prepare; as the authors did);
  /// "causal": the first causal_s seconds, online (prepare is then a no-op).
  Variance variance = Variance::record;
  /// Causal variance window (s), default 2.
  double causal_s = 2.0;
  /// Angle convention: "pitch" (thesis projection, default) or "rig" (Wagyromag, 90° − pitch).
  LimbConvention convention = LimbConvention::pitch;
};

/// The ParamTable fields of KfCommonParams, for a Params struct P deriving from it.
#define IMUBENCH_KF_COMMON_FIELDS(P)                                                                                             \
  choice<P>("form", &P::form,                                                                                                    \
            {{"scaled", KfCommonParams::Form::scaled},                                                                           \
             {"absolute", KfCommonParams::Form::absolute},                                                                       \
             {"inmed2014", KfCommonParams::Form::inmed2014}},                                                                    \
            "noise parameterisation: scaled, absolute (MST 2011) or inmed2014 (the author's scripts)"),                          \
      real<P>("alpha", &P::alpha, -1e15, 1e15, "", "scaled form: R = alpha var(z), > 0 (any in inmed2014); default 50"),         \
      real<P>("beta", &P::beta, -1e15, 1e15, "", "scaled form: Q = beta diag(var w, var z), > 0 (any in inmed2014); default 1"), \
      real<P>("sz", &P::sz, 1e-12, 1e12, "deg^2", "absolute form: measurement variance; default 0.3"),                           \
      real<P>("var_angle", &P::var_angle, 0.0, 1e12, "deg^2", "absolute form: angle process variance; 0.1"),                     \
      real<P>("var_bias", &P::var_bias, 0.0, 1e12, "dps^2", "absolute form: bias process variance; 0.005"), IMUBENCH_KF_RUN_FIELDS(P)

/// The fields of KfCommonParams that are not noise parameters (the gated variants bring their own sets).
#define IMUBENCH_KF_RUN_FIELDS(P)                                                                                                       \
  choice<P>("init", &P::init, {{"first", KfCommonParams::Init::first}, {"zero", KfCommonParams::Init::zero}},                           \
            "first: theta0 = z(1); zero: x0 = 0 (2015 code)"),                                                                          \
      boolean<P>("joseph", &P::joseph, "Joseph-form covariance update"),                                                                \
      choice<P>("variance", &P::variance, {{"record", KfCommonParams::Variance::record}, {"causal", KfCommonParams::Variance::causal}}, \
                "record (whole record, non-causal) or causal"),                                                                         \
      real<P>("causal_s", &P::causal_s, 0.0, 1e6, "s", "causal variance window; default 2"),                                            \
      choice<P>("convention", &P::convention, limb_convention_names(), "angle convention: pitch or rig")

/// Noise terms of one parameter set of the kf family.
struct KfNoise {
  double q_th, q_b, r;
};
KfNoise kf_noise(const KfCommonParams& p, double alpha, double beta, const LimbVariances& v);
/// Throws ParamError unless the scale `name` = v is > 0 or the form is inmed2014 (whose author's
/// search leaves them anywhere on the real line).
void check_kf_scale(const KfCommonParams& p, const char* name, double v);

class Kf : public LimbFilter {
 public:
  struct Params : KfCommonParams {};
  static const ParamTable<Params>& param_table();
  explicit Kf(const Params& p);
  /// Parameter lanes over α and β (angle_kalman_lanes.hpp); kf_quest inherits them.
  static Descriptor describe();

  void prepare(const ImuSeries& series) override;
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;

  /// The filter's state after the last sample, in the units it computes in.
  struct Internals {
    double gain = 0.0;      ///< Kalman gain of the angle K₀ (dimensionless)
    double bias_dps = 0.0;  ///< gyro bias estimate b (deg/s)
    double p_angle = 0.0;   ///< angle variance P₀₀ (deg²)
    template <class F>
    void each(F&& f) const {
      f("gain", gain), f("bias_dps", bias_dps), f("p_angle", p_angle);
    }
  };
  Internals internals() const { return {kf_.k0, kf_.b, kf_.p00}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 protected:
  /// The measured angle z (deg); kf_quest overrides it with the QUEST angle.
  virtual double measure(const Vec3& acc_b, const Vec3* /*mag_b*/) { return limb_projection_deg(acc_b, conv_); }
  /// One filter step on the measured angle z (deg) with the scaled-form set (alpha, beta); the
  /// gated variants (kf_dynamic, kf_quest_dynamic) call it with the set their marker selects.
  void step(double w_dps, double z, double dt, double alpha, double beta);
  /// The state at the first sample, whose measured angle is z (deg).
  void start(double z);
  void prepare_limb(const ImuSeries& series, const LimbInputs& in) override;
  void run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) override;
  /// Lanes on the record variances (the causal ones and the absolute form run each lane alone):
  /// every lane started on the first sample, then run_angle_kalman_lanes.
  void run_recursion_lanes(const std::vector<LimbFilter*>& lanes, const LimbInputs& in,
                           std::vector<std::vector<double>>& angle_deg) override;
  /// The scaled-form sets (α, β) of this filter's steps: kf one; kf_dynamic its smooth and intense ones.
  virtual std::vector<std::pair<double, double>> noise_sets() const { return {{common_.alpha, common_.beta}}; }
  /// The set of each of the n steps after reset() (empty: set 0 throughout); kf_dynamic reads its
  /// marker, advanced as its steps would advance it.
  virtual std::vector<std::uint8_t> noise_set_sequence(std::size_t /*n*/) { return {}; }
  /// True when `o` (a filter of this class) steps on the same model as this one but for the lane
  /// parameters, so the two can share lanes.
  virtual bool same_lane_model(const Kf& o) const;

  KfCommonParams common_;
  LimbVarianceSource var_;
  AngleKalman kf_;
  bool started_ = false;
  bool have_initial_ = false;
  double initial_deg_ = 0.0;
};

}  // namespace imubench
