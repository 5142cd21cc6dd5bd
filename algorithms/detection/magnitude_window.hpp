// Common engine of the Skog-family magnitude detectors amvd, amd, ared, shod
// (docs/studies/detection.md#magnitude-detectors-amvd-amd-ared-and-shod):
// O(1)-per-sample sliding window sums (cost independent of W) for the windowed-sum form, and the
// per-sample `olivares2015` form of the authors' 2015 MATLAB code.
#pragma once

#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/detection/detection_input.hpp"

namespace imubench::detection {

/// The magnitude detectors (AMVD, AMD, ARED, SHOD) are benchmarked at the short and long ends of the
/// thesis grids' windows beside their defaults.
Descriptor magnitude_descriptor();

enum class MagnitudeKind { amvd, amd, ared, shod };
/// sum: Skog's windowed sum; olivares2015: the authors' per-sample form (ignores align).
enum class MagnitudeForm { sum, olivares2015 };

struct MagnitudeConfig {
  MagnitudeKind kind = MagnitudeKind::amvd;
  std::size_t window = 16;  ///< W (samples)
  MagnitudeForm form = MagnitudeForm::sum;
  Align align = Align::centre;
  double var_acc = 1.0;  ///< sigma_a^2 in detector units
  double var_gyr = 1.0;  ///< sigma_w^2 in detector units
  double gravity = 1.0;  ///< g of amd/shod in detector units (sum form)
  double g_unit = 1.0;   ///< 1 g in detector units: the olivares2015 form hard-codes 1 g
};

/// Windowed-sum statistic for every window start s = 0 .. L-W (W clipped to L), normalised as the
/// score: amvd (1/(s_a^2 W)) sum|a-abar|^2, amd (1/(s_a^2 W)) sum(|a|-g)^2, ared (1/(s_w^2 W)) sum|w|^2,
/// shod (1/W) sum[|a - g abar/|abar||^2/s_a^2 + |w|^2/s_w^2]. Sums restart every 4096 steps.
std::vector<double> magnitude_window_values(const DetectorSignals& s, const MagnitudeConfig& c);

/// The full per-sample score (both forms, every alignment).
std::vector<double> magnitude_score(const DetectorSignals& s, const MagnitudeConfig& c);

/// The parameters of AMVD, AMD, ARED and SHOD (each binds those it uses and sets its own defaults).
struct MagnitudeParams {
  int window = 16;                ///< W (samples, >= 2)
  double threshold = 1.0;         ///< decision threshold (score units)
  double var_acc = 1.0;           ///< sigma_a^2 (detector acc units squared)
  double var_gyr = 1.0;           ///< sigma_w^2 (detector rate units squared)
  double gravity_m_s2 = 9.80665;  ///< g of the sum form (amd, shod)
  MagnitudeForm form = MagnitudeForm::sum;  ///< sum or olivares2015
  Align align = Align::centre;              ///< centre, authors or block (pyshoe)
  Units units = Units::g_dps;               ///< g_dps or si: the units of the variances and the score
};

/// The table fields every magnitude detector shares (P derives from MagnitudeParams).
#define IMUBENCH_MAGNITUDE_FORM_FIELDS(P)                                                                                         \
  choice<P>("form", &P::form, {{"sum", detection::MagnitudeForm::sum}, {"olivares2015", detection::MagnitudeForm::olivares2015}}, \
            "sum: Skog windowed sum; olivares2015: authors' per-sample form"),                                                    \
      detection::align_choice<P>(&P::align, "window", true), detection::units_choice<P>(&P::units)

/// The score of a magnitude detector of kind k with these parameters on an SI series.
std::vector<double> magnitude_detector_score(const ImuSeries& series, MagnitudeKind k, const MagnitudeParams& p);

/// Base of AMVD, AMD, ARED and SHOD: the windowed statistic of kind K against a threshold.
template <MagnitudeKind K>
class MagnitudeDetector : public MotionDetector {
 public:
  explicit MagnitudeDetector(const MagnitudeParams& p) : p_(p) {}
  static Descriptor describe() { return magnitude_descriptor(); }
  std::vector<double> score(const ImuSeries& series) const override { return magnitude_detector_score(series, K, p_); }
  double threshold() const override { return p_.threshold; }

 protected:
  MagnitudeParams p_;
};

}  // namespace imubench::detection
