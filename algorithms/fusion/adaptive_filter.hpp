// The thesis's adaptive 1-D fusion scheme around an AdaptiveKernel (docs/studies/orientation.md;
// Olivares et al., Meas. Sci. Technol. 22:025801, 2011): input u = integrated gyro angle θg
// (regressor of the last L values, zero-padded), desired d = accelerometer projection θa, output
// y = wᵀu, w(0) = e₁. An offset c is added to θg and θa and removed from the output: with L = 1 the
// filter is a time-varying gain, w ≈ (θa + c)/(θg + c), which can only remove an additive drift
// while θg + c stays far from zero. `offset_rule` says how c is chosen: "fixed" (c = offset_deg,
// the authors' code: 300 or 8000) or "record_min" (c = offset_deg + max(0, −min θg) over the record,
// computed in prepare(): non-causal, like the kf's record variances), so that θg + c never falls
// below offset_deg. With "fixed" a gyro angle drifting below −offset_deg makes θg + c cross zero,
// where w must pass through infinity: the normalised updates (÷ uᵀu) blow up and the RLS family's
// fit fails with them (tests/fusion/test_adaptive_drift_data.cpp: 11–50x the kf's RMSE).
// The (R) variants (RECONSTRUCTION) use desired = drift b = θg − θa (or its least-squares line over
// the record, `detrend = "line"`) and angle = θg − y.
// Unit exception: computes in deg and deg/s (the step sizes were defined so); inputs/outputs SI.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/fusion/adaptive_kernels.hpp"
#include "algorithms/fusion/limb_common.hpp"

namespace imubench {

struct AdaptiveParams {
  enum class DeltaSemantics { covariance, toolbox };
  enum class OffsetRule { fixed, record_min };
  enum class Detrend { none, line };
  /// Filter length L (taps), default 1 (the thesis optimum).
  int L = 1;
  /// Step size μ (lms, nlms, mnlms); per-method default (lms 1e-6, nlms 0.1, mnlms 0.1).
  double mu = 0.1;
  /// Regularisation ε of the normalised updates (deg²), default 1e-6.
  double eps = 1e-6;
  /// mnlms power forgetting ρ, default 0.99 (RECONSTRUCTION).
  double rho = 0.99;
  /// Forgetting factor λ (rls family), default 0.99; (0, 1] unless allow_lambda_gt1.
  double lambda = 0.99;
  /// Initialisation δ (rls family); default rls 100, hrls/qrdrls 10. See delta_semantics.
  double delta = 100.0;
  /// "covariance": P(0) = δI for all three (so hrls ≡ qrdrls ≡ rls); "toolbox" (RECONSTRUCTION of
  /// the MATLAB adaptfilt arguments): rls P(0) = δI, hrls S(0) = δI, qrdrls R(0) = δI.
  DeltaSemantics delta_semantics = DeltaSemantics::covariance;
  /// Allow λ > 1 (only to rerun the thesis's λ > 1 grid points; may diverge). Default false.
  bool allow_lambda_gt1 = false;
  /// Offset added to θg and θa before filtering and removed from the output (deg), default 0; with
  /// offset_rule = "record_min" the smallest offset (see the file comment).
  double offset_deg = 0.0;
  /// "fixed" (default: the authors' code) or "record_min" (offset_deg + max(0, −min θg) over the record).
  OffsetRule offset_rule = OffsetRule::fixed;
  /// (R) variants: "none" (desired = b) or "line" (least-squares line of b over the record, prepare()).
  Detrend detrend = Detrend::none;
  /// Angle convention: "pitch" (thesis projection, default) or "rig".
  LimbConvention convention = LimbConvention::pitch;
};

#define IMUBENCH_ADAPTIVE_LEN_FIELD(P) integer<P, int>("L", &P::L, 1, 1000, "taps", "filter length; default 1")
#define IMUBENCH_ADAPTIVE_TAIL_FIELDS(P)                                                                                \
  real<P>("offset_deg", &P::offset_deg, -1e6, 1e6, "deg", "offset added to the inputs, removed from the output"),       \
      choice<P>("offset_rule", &P::offset_rule,                                                                         \
                {{"fixed", AdaptiveParams::OffsetRule::fixed}, {"record_min", AdaptiveParams::OffsetRule::record_min}}, \
                "fixed: offset_deg; record_min: offset_deg + max(0, -min gyro angle) over the record"),                 \
      choice<P>("convention", &P::convention, limb_convention_names(), "angle convention: pitch or rig")
#define IMUBENCH_LMS_FIELDS(P)                                                                  \
  IMUBENCH_ADAPTIVE_LEN_FIELD(P), real<P>("mu", &P::mu, 0.0, 1e12, "", "step size mu"),          \
      real<P>("eps", &P::eps, 0.0, 1e12, "deg^2", "normalisation regulariser; default 1e-6"),   \
      real<P>("rho", &P::rho, 0.0, 1.0, "", "mnlms power forgetting; default 0.99 (reconstruction)"), \
      IMUBENCH_ADAPTIVE_TAIL_FIELDS(P)
#define IMUBENCH_RLS_FIELDS(P)                                                                                                      \
  IMUBENCH_ADAPTIVE_LEN_FIELD(P), real<P>("lambda", &P::lambda, 1e-6, 2.0, "", "forgetting factor; (0,1] unless allow_lambda_gt1"), \
      real<P>("delta", &P::delta, 1e-15, 1e15, "", "initialisation: P(0) = delta I (covariance semantics)"),                        \
      choice<P>("delta_semantics", &P::delta_semantics,                                                                             \
                {{"covariance", AdaptiveParams::DeltaSemantics::covariance}, {"toolbox", AdaptiveParams::DeltaSemantics::toolbox}}, \
                "covariance: P(0) = delta I for all; toolbox: MATLAB adaptfilt meaning (reconstruction)"),                          \
      boolean<P>("allow_lambda_gt1", &P::allow_lambda_gt1, "allow lambda > 1 (thesis grid points; may diverge)"),                   \
      IMUBENCH_ADAPTIVE_TAIL_FIELDS(P)
#define IMUBENCH_DETREND_FIELD(P)                                                                                       \
  choice<P>("detrend", &P::detrend, {{"none", AdaptiveParams::Detrend::none}, {"line", AdaptiveParams::Detrend::line}}, \
            "(R) desired: raw drift or its least-squares line")

class AdaptiveLimbFilter : public LimbFilter {
 public:
  /// drift: the (R) variant.
  AdaptiveLimbFilter(const AdaptiveParams& p, AdaptiveKind kind, bool drift);
  /// The behavioural tests run the family on the authors' 300 deg input offset (an L = 1 gain
  /// cannot remove an additive drift near 0 deg).
  static Descriptor describe();
  /// The RLS family: as describe(), plus its ramp lag λ / (1 − λ) samples at the default λ = 0.99,
  /// and with `long_filters` the benchmarks at the thesis grids' longer L (5, 10).
  static Descriptor describe_rls(bool long_filters);
  /// The descriptor's lane parameters of a kernel (adaptive_lanes.hpp): the lms family's μ, ε, ρ
  /// and hrls/qrdrls's δ, λ at a fixed L; none for rls.
  static std::vector<std::string> lane_params_of(AdaptiveKind kind);

  void prepare(const ImuSeries& series) override;
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;

  /// The kernel's gain and the scheme's inputs after the last sample (deg, as the filter computes).
  struct Internals {
    double w0 = 0.0;           ///< first weight w₀: with L = 1 the gain, w ≈ (θa + c)/(θg + c) (dimensionless)
    double theta_g_deg = 0.0;  ///< integrated gyro angle θg (deg)
    double offset_deg = 0.0;   ///< offset c in use (deg; offset_rule)
    bool diverged = false;     ///< an output was not finite since reset()
    template <class F>
    void each(F&& f) const {
      f("w0", w0), f("theta_g_deg", theta_g_deg), f("offset_deg", offset_deg), f("diverged", diverged);
    }
  };
  Internals internals() const { return {kernel_.weights()[0], theta_g_, offset_, diverged_}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 protected:
  void prepare_limb(const ImuSeries& series, const LimbInputs& in) override;
  void run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) override;
  /// Lanes of one L, offset and detrend line: the kernel inputs once, then run_adaptive_lanes.
  void run_recursion_lanes(const std::vector<LimbFilter*>& lanes, const LimbInputs& in,
                           std::vector<std::vector<double>>& angle_deg) override;

 private:
  /// One sample: ta the accelerometer angle (deg), w the rate (deg/s).
  void step(double ta, double w, double dt);
  /// The kernel's desired value at sample n (tg = θg after the sample, ta = θa) and the angle (deg)
  /// of its output y: shared by step() and the lanes.
  double desired(double ta, double tg, std::size_t n) const {
    if (!drift_) return ta + offset_;
    return have_line_ ? line_a_ + line_b_ * static_cast<double>(n) : tg - ta;
  }
  double angle_of(double y, double tg) const { return drift_ ? tg - y : y - offset_; }
  /// True when `o` runs the same kernel inputs as this filter (equal L, offset and detrend line).
  bool same_inputs(const AdaptiveLimbFilter& o) const;
  /// prepare()'s record statistics from per-sample ta(k) and w(k) dt(k): the offset (offset_rule)
  /// and the drift line of detrend = "line".
  template <class Ta, class Wdt>
  void scan_record(std::size_t n, Ta ta_of, Wdt wdt_of);

  AdaptiveParams p_;
  bool drift_;
  AdaptiveKernel kernel_;
  std::vector<double> u_;
  double theta_g_ = 0.0;
  double offset_ = 0.0;  // c: offset_deg, or the record_min offset of the last prepare()
  bool started_ = false, diverged_ = false;
  std::size_t n_ = 0;
  bool have_line_ = false;
  double line_a_ = 0.0, line_b_ = 0.0;  // b(n) ≈ a + b n (n = sample index)
};

/// One member of the adaptive family: kernel K, the (R) variant when Drift, parameters P (the
/// family's AdaptiveParams with the member's defaults). Each member's .cpp instantiates it once.
template <AdaptiveKind K, bool Drift, class P>
class AdaptiveMember : public AdaptiveLimbFilter {
 public:
  using Params = P;
  static constexpr bool kRlsFamily = K == AdaptiveKind::rls || K == AdaptiveKind::hrls || K == AdaptiveKind::qrdrls;
  static const ParamTable<Params>& param_table();
  explicit AdaptiveMember(const Params& p) : AdaptiveLimbFilter(p, K, Drift) {}
  /// The RLS family adds its ramp lag and, without the (R) detrend, the long-L benchmarks.
  static Descriptor describe() {
    Descriptor d = kRlsFamily ? describe_rls(!Drift) : AdaptiveLimbFilter::describe();
    d.lane_params = lane_params_of(K);
    return d;
  }
};

template <AdaptiveKind K, bool Drift, class P>
const ParamTable<P>& AdaptiveMember<K, Drift, P>::param_table() {
  if constexpr (kRlsFamily && Drift) {
    static const ParamTable<P> t{IMUBENCH_RLS_FIELDS(P), IMUBENCH_DETREND_FIELD(P)};
    return t;
  } else if constexpr (kRlsFamily) {
    static const ParamTable<P> t{IMUBENCH_RLS_FIELDS(P)};
    return t;
  } else if constexpr (Drift) {
    static const ParamTable<P> t{IMUBENCH_LMS_FIELDS(P), IMUBENCH_DETREND_FIELD(P)};
    return t;
  } else {
    static const ParamTable<P> t{IMUBENCH_LMS_FIELDS(P)};
    return t;
  }
}

}  // namespace imubench
