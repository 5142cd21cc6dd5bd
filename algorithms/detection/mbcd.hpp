// MBCD: memory-based CUSUM detector with a Gaussian kernel (thesis proposal of A. Olivares, after
// Nikovski & Jain, IEEE INDIN 2007),
// docs/studies/detection.md#memory-based-detectors-mbgtd-and-mbcd. Built: the published form
// T = max_{i<j} sum_{l=j}^N log(mean_{k in after} w_lk / mean_{k in before} w_lk) (the slide's exponent
// sign typo fixed, no clipping), and `form = "olivares2015"`, the authors' 2015 variant (per-point
// before/after windows, max(0, .), buffer-start alignment).
#pragma once

#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/core/detector.hpp"
#include "algorithms/core/params.hpp"
#include "algorithms/detection/detector_choices.hpp"

namespace imubench {

class Mbcd final : public MotionDetector {
 public:
  enum class Form { published, olivares2015 };
  struct Params {
    /// Buffer length N = W (samples, >= 2). Default 13 (thesis real optimum 12.62).
    int window = 13;
    /// Kernel bandwidth lambda (input units). Default 30 (|a| in g: nearly flat kernel).
    double lambda = 30.0;
    /// Decision threshold (nats). Default 3.5e-6 (thesis MBCD-ACC 3.468e-6).
    double threshold = 3.5e-6;
    /// published (default) or olivares2015.
    Form form = Form::published;
    /// Scalar input: acc, sum, prod, gyr (detector units). Default acc.
    detection::ScalarInput input = detection::ScalarInput::acc;
    /// centre (default) or authors (buffer start, tail = last valid value). olivares2015 always
    /// uses the authors' mapping.
    detection::Align align = detection::Align::centre;
    /// g_dps (default) or si.
    detection::Units units = detection::Units::g_dps;
  };
  static const ParamTable<Params>& param_table();
  explicit Mbcd(const Params& p);
  static Descriptor describe();

  std::vector<double> score(const ImuSeries& series) const override;
  double threshold() const override { return p_.threshold; }
  /// The CUSUM of the window's kernel sums grows with the window.
  double window_scaled_threshold(double ratio) const override { return p_.threshold * ratio; }

 private:
  Params p_;
};

}  // namespace imubench
