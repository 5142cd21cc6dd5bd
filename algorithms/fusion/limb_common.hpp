// Shared pieces of the 1-D limb-angle filters (docs/studies/orientation.md#common-conventions): the
// accelerometer projection angle, the rate about the segment axis, record/causal variances, and the
// quaternion a 1-D estimate stands for. Not an algorithm itself (no registry line).
//
// Unit exception (declared in every 1-D filter's Params doc): the 1-D filters compute in deg and
// deg/s because the thesis defined their variance-scaled parameters and step sizes in degrees;
// their inputs (ImuSeries, update()) and outputs (angle() in rad, q_eb()) stay SI.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/filter.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/core/types.hpp"

namespace imubench {

/// "pitch": thesis projection θ = atan2(−u_x, √(u_y² + u_z²)), rate = gyro y (rotation about body y).
/// "rig": Wagyromag convention θ_rig = atan2(√(u_y² + u_z²), −u_x) = 90° − θ; the rig
///        preprocessing makes gyro y equal dθ_ref/dt, so the rate is gyro y there too
///        (docs/studies/orientation.md#preprocessing).
enum class LimbConvention { pitch, rig };
/// The texts of the `convention` parameter.
inline const ChoiceNames<LimbConvention>& limb_convention_names() {
  static const ChoiceNames<LimbConvention> n{{"pitch", LimbConvention::pitch}, {"rig", LimbConvention::rig}};
  return n;
}

/// Projection angle (deg) of a body-frame "up" vector (the accelerometer at rest, or R(q)ᵀe_z).
double limb_projection_deg(const Vec3& up_b, LimbConvention c);
/// Rate about the segment axis (deg/s).
inline double limb_rate_dps(const Vec3& gyr_b, LimbConvention /*c*/) { return gyr_b.y() * 57.29577951308232; }
/// The 1-D angle of a 3-D attitude in a convention (project its gravity axis,
/// docs/studies/orientation.md#common-conventions), deg.
double limb_angle_of_quat_deg(const Quat& q_eb, LimbConvention c);
/// A zero-heading attitude whose limb angle (in convention c) is angle_deg.
Quat limb_quat(double angle_deg, LimbConvention c);

/// Population mean and variance accumulator (Welford).
struct RunningVariance {
  std::size_t n = 0;
  double mean = 0.0, m2 = 0.0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  double variance() const { return n > 0 ? m2 / static_cast<double>(n) : 0.0; }
};

/// Record variances of the two 1-D inputs over a whole series: θa (deg²) and ω (deg²/s²), population
/// form (÷ n), with the sample count n.
struct LimbVariances {
  double var_z = 0.0, var_w = 0.0;
  std::size_t n = 0;
};
LimbVariances limb_record_variances(const ImuSeries& s, LimbConvention c);

/// The per-sample inputs of the accelerometer-projection 1-D filters in one convention, computed once
/// per series: the projection's atan2 costs more than a kf step, and a tuner runs the same signal
/// hundreds of times. z and w are bitwise what update() computes from the same sample.
struct LimbInputs {
  LimbConvention conv = LimbConvention::pitch;
  std::string measurement;    ///< "" = the accelerometer projection; else LimbFilter::limb_inputs_key()
  std::vector<double> z_deg;  ///< limb_projection_deg(acc_b[k], conv), or that measurement's angle
  std::vector<double> w_dps;  ///< limb_rate_dps(gyr_b[k], conv)
  std::vector<double> dt_s;   ///< series.dt(k)
  LimbVariances record;       ///< limb_record_variances(series, conv)
  std::size_t size() const { return z_deg.size(); }
};
LimbInputs make_limb_inputs(const ImuSeries& s, LimbConvention c);
/// The batch inputs with z_deg[k] = measured_deg(k) (called once per sample, k ascending), the limb
/// rate and dt; the record variances from the same sums in the same order as the streaming prepare().
template <class MeasuredDeg>
LimbInputs limb_inputs_with(const ImuSeries& s, LimbConvention c, MeasuredDeg&& measured_deg) {
  LimbInputs in;
  in.conv = c;
  in.z_deg.resize(s.size());
  in.w_dps.resize(s.size());
  in.dt_s.resize(s.size());
  RunningVariance z, w;
  for (std::size_t k = 0; k < s.size(); ++k) {
    in.z_deg[k] = measured_deg(k);
    in.w_dps[k] = limb_rate_dps(s.gyr_b[k], c);
    in.dt_s[k] = s.dt(k);
    z.add(in.z_deg[k]);
    w.add(in.w_dps[k]);
  }
  in.record = {z.variance(), w.variance(), z.n};
  return in;
}

/// Variance source of the variance-scaled filters: "record" (whole record, non-causal, set by
/// prepare) or "causal" (the first causal_s seconds, accumulated online, then frozen).
class LimbVarianceSource {
 public:
  /// `sample`: the record variances in the sample form (÷ (n − 1), MATLAB's var()) instead of ÷ n.
  void configure(bool causal, double causal_s, bool sample = false) { causal_ = causal, causal_s_ = causal_s, sample_ = sample; }
  /// From prepare(): the record values (ignored in causal mode).
  void set_record(const LimbVariances& v) {
    if (causal_) return;
    record_ = v, have_record_ = true;
    if (sample_ && v.n > 1) {
      const double f = static_cast<double>(v.n) / static_cast<double>(v.n - 1);
      record_.var_z *= f, record_.var_w *= f;
    }
  }
  void reset() { t_ = 0.0, z_ = {}, w_ = {}; }
  /// True when update() returns the same variances for every sample (record mode after set_record):
  /// then v holds them, so a batch loop can hoist the noise terms.
  bool constant(LimbVariances& v) const;
  /// Feeds one sample (causal mode and record mode without prepare) and returns the variances to use.
  LimbVariances update(double z, double w, double dt);

 private:
  bool causal_ = false, have_record_ = false, sample_ = false;
  double causal_s_ = 2.0, t_ = 0.0;
  LimbVariances record_;
  RunningVariance z_, w_;
};

/// Base of the 1-D filters: the state is one angle (deg) in the filter's convention; q_eb() is the
/// zero-heading attitude with that angle, so the 3-D metrics still apply (inclination only).
class LimbFilter : public OrientationFilter {
 public:
  explicit LimbFilter(LimbConvention c) : conv_(c) {}
  /// Every 1-D filter has the batch path (run_limb): the benchmarks time it beside streaming.
  static Descriptor describe() {
    Descriptor d;
    d.bench_batch = true;
    return d;
  }
  Quat q_eb() const override { return limb_quat(angle_deg_, conv_); }
  double angle() const override { return deg2rad(angle_deg_); }
  double angle_deg() const { return angle_deg_; }
  LimbConvention convention() const { return conv_; }
  /// False for a filter without a batch path: its run() stays the streaming loop and run_limb()
  /// refuses it. Every 1-D filter has one now.
  virtual bool takes_limb_inputs() const { return true; }
  /// Names the measurement z of the batch inputs: "" = the accelerometer projection (default);
  /// kf_quest* give their QUEST settings. Inputs of a series with equal (convention, key) are
  /// interchangeable, so a caller can compute them once for many parameter sets.
  virtual std::string limb_inputs_key() const { return ""; }
  /// The batch inputs of a series for this filter (make_limb_inputs unless the measurement differs).
  virtual LimbInputs make_inputs(const ImuSeries& series) const { return make_limb_inputs(series, conv_); }
  /// Batch form over precomputed inputs of `series` in convention(): the numbers of
  /// run_streaming(series, with_q), with one virtual call per series instead of per sample.
  FilterOutput run_limb(const ImuSeries& series, const LimbInputs& in, bool with_q);
  /// The batch inputs as a shared input: inputs of a series with equal (convention, measurement key)
  /// are interchangeable, so the next run() takes the preset ones instead of computing them.
  std::vector<SharedInput> shared_inputs() override;
  /// Parameter lanes: every lane prepared and reset on the same batch inputs (lanes[0]'s preset
  /// ones, else computed once), then run_recursion_lanes; lanes of another class, convention or
  /// measurement fall back to OrientationFilter::run_lanes.
  std::vector<FilterOutput> run_lanes(const std::vector<OrientationFilter*>& lanes, const ImuSeries& series, bool with_q,
                                      bool with_angle) override;

 protected:
  bool angle_is_output() const override { return true; }
  FilterOutput run_batch(const ImuSeries& series, bool with_q, bool with_angle) override;
  /// prepare() with the record statistics taken from the inputs.
  virtual void prepare_limb(const ImuSeries& series, const LimbInputs& in) = 0;
  /// The per-sample recursion after reset(): appends the angle (deg) after each sample to angle_deg.
  virtual void run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) = 0;
  /// run_recursion of every lane (filters of this class, prepared and reset) into angle_deg[i]; a
  /// filter with a lane kernel overrides it. Default: each lane's run_recursion in turn.
  virtual void run_recursion_lanes(const std::vector<LimbFilter*>& lanes, const LimbInputs& in,
                                   std::vector<std::vector<double>>& angle_deg);

  LimbConvention conv_;
  double angle_deg_ = 0.0;

 private:
  /// run_limb's output from the recursion's angles (deg): the attitudes when with_q, the angles in rad.
  FilterOutput limb_output(std::vector<double> angle_deg, bool with_q) const;

  std::shared_ptr<const LimbInputs> preset_inputs_;  // consumed by the next run()
};

}  // namespace imubench
