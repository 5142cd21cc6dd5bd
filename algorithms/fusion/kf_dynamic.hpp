// kf_dynamic — the dynamic (gated) 1-D limb-angle Kalman filter
// (docs/studies/orientation.md#gated-fusion-inmed-2014): the kf model (scaled noise form, record
// variances) with two parameter sets, one for smooth and one for intense motion, switched per
// sample by a marker. After Olivares et al., "Using frequency analysis to improve the precision of
// human body posture algorithms", INMED 2014 (gating by the FSD detector) and the thesis's dynamic
// Kalman (α1, α2 with β = 1 = `switch = "R"`, the default; `switch = "RQ"` = INMED's (α1, β1, α2,
// β2)). The marker comes from any registered detector run over the record in prepare() (default
// fsd, γ = 6 dB, align = "authors"), or from the synthesizer's intensity class (`detector =
// "oracle"`). Without prepare() the smooth set is used throughout (reported by the diagnostic
// marker_missing). `form = "inmed2014"` is kf's form of that name (the author's fusionGKF; with
// switch = "RQ" and the parameter order (α1, α2, β1, β2) his G-KF). Unit exception: computes in deg
// and deg/s like kf; inputs/outputs SI.
#pragma once

#include "algorithms/fusion/gated_marker.hpp"
#include "algorithms/fusion/kf.hpp"

namespace imubench {

/// The two scaled-form parameter sets of the gated kf variants (set 1 smooth, set 2 intense).
struct KfGatedSets {
  enum class Switching { R, RQ };
  /// "R" (thesis, default): α1/α2 switch, β = 1; "RQ" (INMED 2014): (α1, β1) / (α2, β2) switch.
  Switching switching = Switching::R;
  /// Smooth-motion measurement-noise scale α1 (dimensionless), default 1 (trust the accelerometer).
  double alpha1 = 1.0;
  /// Intense-motion measurement-noise scale α2 (dimensionless), default 100.
  double alpha2 = 100.0;
  /// Smooth-motion process-noise scale β1 (switch RQ only), default 1; INMED's start is 100.
  double beta1 = 1.0;
  /// Intense-motion process-noise scale β2 (switch RQ only), default 1; INMED's start is 0.1.
  double beta2 = 1.0;
};

#define IMUBENCH_KF_GATED_FIELDS(P)                                                                                            \
  choice<P>("switch", &P::switching, {{"R", KfGatedSets::Switching::R}, {"RQ", KfGatedSets::Switching::RQ}},                   \
            "R: alpha1/alpha2 with beta = 1 (thesis); RQ: (alpha, beta) pairs (INMED)"),                                       \
      choice<P>("form", &P::form, {{"scaled", KfCommonParams::Form::scaled}, {"inmed2014", KfCommonParams::Form::inmed2014}},  \
                "noise form: scaled, or inmed2014 (the author's scripts; see kf)"),                                            \
      real<P>("alpha1", &P::alpha1, -1e15, 1e15, "", "smooth-motion R = alpha1 var(z), > 0 (any in inmed2014); default 1"),    \
      real<P>("alpha2", &P::alpha2, -1e15, 1e15, "", "intense-motion R = alpha2 var(z), > 0 (any in inmed2014); default 100"), \
      real<P>("beta1", &P::beta1, -1e15, 1e15, "", "smooth-motion Q scale (switch RQ), > 0 (any in inmed2014); default 1"),    \
      real<P>("beta2", &P::beta2, -1e15, 1e15, "", "intense-motion Q scale (switch RQ), > 0 (any in inmed2014); default 1")

class KfDynamic : public Kf {
 public:
  struct Params : KfCommonParams, MarkerParams, KfGatedSets {};
  static const ParamTable<Params>& param_table();
  KfDynamic(const Params& p, const DetectorFactory& detectors);
  /// Parameter lanes over both sets (α1, α2, β1, β2), on one marker; kf_quest_dynamic inherits them.
  static Descriptor describe();

  void prepare(const ImuSeries& series) override;
  void reset(double fs_hz, const Quat* initial) override;
  void update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) override;
  std::vector<SharedInput> shared_inputs() override;

  /// kf's state and the marker's.
  struct Internals : Kf::Internals {
    MarkerInternals marker;
    template <class F>
    void each(F&& f) const {
      Kf::Internals::each(f), marker.each(f);
    }
  };
  Internals internals() const { return {Kf::internals(), marker_.internals()}; }
  Diagnostics diagnostics() const override { return diagnostics_of(internals()); }

 protected:
  /// One step on the measured angle z (deg) with the set the next marker sample selects.
  void gated_step(double w_dps, double z, double dt);
  void prepare_limb(const ImuSeries& series, const LimbInputs& in) override;
  void run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) override;
  std::vector<std::pair<double, double>> noise_sets() const override;
  std::vector<std::uint8_t> noise_set_sequence(std::size_t n) override;
  bool same_lane_model(const Kf& o) const override;

  KfGatedSets sets_;
  GatedMarker marker_;
  bool rq_ = false;  // switch RQ
};

}  // namespace imubench
