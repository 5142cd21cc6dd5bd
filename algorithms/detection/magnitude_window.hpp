// Common engine of the Skog-family magnitude detectors amvd, amd, ared, shod (spec-detection §2.2):
// O(1)-per-sample sliding window sums (cost independent of W) for the windowed-sum form, and the
// per-sample `olivares2015` form of the authors' 2015 MATLAB code.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/descriptor.hpp"
#include "algorithms/detection/detection_input.hpp"

namespace imubench::detection {

/// The magnitude detectors (AMVD, AMD, ARED, SHOD) are benchmarked at the short and long ends of the
/// thesis grids' windows beside their defaults.
Descriptor magnitude_descriptor();

enum class MagnitudeKind { amvd, amd, ared, shod };

struct MagnitudeConfig {
  MagnitudeKind kind = MagnitudeKind::amvd;
  std::size_t window = 16;  ///< W (samples)
  std::string form = "sum";  ///< "sum" (Skog windowed sum) or "olivares2015"
  std::string align = "centre";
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

}  // namespace imubench::detection
