// The smooth/intense marker of the gated (dynamic) filters kf_dynamic, kf_quest_dynamic, ekf_gated
// and ekf_quest_gated (docs/studies/orientation.md#gated-fusion-inmed-2014): m(n) ∈ {0 smooth, 1
// intense} per sample, from any registered MotionDetector (built through the DetectorFactory the
// registry hands the filter) run over the whole record in prepare() (the detectors' windows are
// non-causal anyway), or the synthesizer's intensity class ("oracle", synthetic data only).
// Not an algorithm itself (no registry line).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/detector.hpp"
#include "algorithms/core/filter.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/core/types.hpp"

namespace imubench {

struct MarkerParams {
  enum class Align { authors, centre };
  /// The texts of `align`: the values of the detectors' own `align` parameter.
  static const ChoiceNames<Align>& align_names() {
    static const ChoiceNames<Align> n{{"authors", Align::authors}, {"centre", Align::centre}};
    return n;
  }
  /// Marker source: a registered detector (default "fsd", the thesis/INMED gating) or "oracle"
  /// (truth.intensity of a synthesized series, synthetic data only).
  std::string detector = "fsd";
  /// Detector threshold in the detector's own units; NaN (default) = 6 dB for fsd (INMED 2014's γ)
  /// and the detector's own default otherwise.
  double detector_threshold = std::numeric_limits<double>::quiet_NaN();
  /// Window/frame-to-sample mapping passed to detectors that have one: "authors" (default, as
  /// INMED 2014: the frame decision written to all its samples, later frames overwrite) or
  /// "centre".
  Align align = Align::authors;
};

#define IMUBENCH_MARKER_FIELDS(P)                                                                                                      \
  choice<P>("detector", &P::detector, {}, "marker source: a registered detector (default fsd) or oracle (synthetic intensity class)"), \
      real<P>("detector_threshold", &P::detector_threshold, -1e12, 1e12, "detector units",                                             \
              "detector threshold; NaN = 6 dB for fsd, the detector's default otherwise"),                                             \
      choice<P>("align", &P::align, MarkerParams::align_names(), "detector frame-to-sample mapping; default authors")

/// One marker sample per series sample (1 intense).
using MarkerSeq = std::vector<std::uint8_t>;

/// The marker's state: what the gated filters report beside their own.
struct MarkerInternals {
  int marker = 0;                  ///< the last sample's marker (1 intense)
  double intense_fraction = 0.0;   ///< fraction of the prepared samples marked intense
  std::size_t marker_missing = 0;  ///< samples without a marker since the last prepare (the smooth set used)
  template <class F>
  void each(F&& f) const {
    f("marker", marker), f("intense_fraction", intense_fraction), f("marker_missing", static_cast<double>(marker_missing));
  }
};

class GatedMarker {
 public:
  /// Checks the detector and its settings now (ParamError at construction, naming them).
  GatedMarker(const MarkerParams& p, DetectorFactory detectors);
  /// Computes the marker of the whole record (or takes the one preset() gave). Throws
  /// std::invalid_argument for "oracle" without truth.intensity of the series' length.
  void prepare(const ImuSeries& series);
  /// The marker of a series as prepare() computes it, without keeping it.
  std::shared_ptr<const MarkerSeq> compute(const ImuSeries& series) const;
  /// Names the marker source (detector and its parameters): equal keys give equal markers of a series.
  const std::string& key() const { return key_; }
  /// The next prepare() takes m (from compute() of the same series by a marker of the same key)
  /// instead of running the detector again: the marker does not depend on the filter's parameters,
  /// so a tuner evaluating many parameter sets on one series computes it once.
  void preset(std::shared_ptr<const MarkerSeq> m) { preset_ = std::move(m); }
  void reset() { k_ = 0, last_ = 0; }
  /// The marker of the next sample (1 intense). Without prepare() (or past the prepared record)
  /// the smooth set is used and missing() reports it.
  int next() {
    const std::size_t k = k_++;
    if (k < n_) return last_ = m_[k];
    ++missing_;
    return last_ = 0;
  }
  /// Samples that had no marker since the last prepare.
  std::size_t missing() const { return missing_; }
  /// Fraction of the prepared samples marked intense.
  double intense_fraction() const;
  MarkerInternals internals() const { return {last_, intense_fraction(), missing_}; }
  /// The marker as a filter's shared input (OrientationFilter::shared_inputs): computed once per
  /// series by whoever evaluates many parameter sets on it, then preset here.
  SharedInput shared_input();

 private:
  MarkerParams p_;
  DetectorFactory detectors_;
  bool oracle_;  // detector = "oracle": the synthesizer's intensity class
  ParamSet detector_params_;
  std::string key_;
  std::shared_ptr<const MarkerSeq> marker_, preset_;
  const std::uint8_t* m_ = nullptr;  // marker_'s data and size, read per sample
  std::size_t n_ = 0, k_ = 0, missing_ = 0;
  int last_ = 0;  // the last next()
};

}  // namespace imubench
