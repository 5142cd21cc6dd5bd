// Input-data optimizer (the thesis's proposal, docs/studies/calibration.md#coverage-check): how
// well the sample directions cover the sphere, as the number of empty bins of an 80 (theta) x 100
// (phi) = 8000-bin histogram around a linear sphere-fit centre. Valid iff empty < threshold; the
// threshold is ROC-tuned per N bucket by the engine (calib_coverage) and passed in, never read from
// a file here.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "algorithms/core/calibrator.hpp"

namespace imubench {

struct CoverageParams {
  int rows = 80;            ///< theta bins (thesis: 80)
  int cols = 100;           ///< phi bins (thesis: 100)
  bool equal_area = false;  ///< rows equal in sin(theta) (default: equal-angle, the thesis's)
  /// Thresholds per N bucket: (N, empty-bin threshold), sorted by N; the nearest bucket in log N
  /// applies; below the smallest N the count is reported, not enforced. Empty: nothing enforced.
  std::vector<std::pair<double, double>> thresholds;
};

/// The coverage report of a set of raw samples (centre from the linear sphere fit, fallback the
/// midpoint of the per-axis ranges).
CoverageReport coverage(const std::vector<Vec3>& y, const CoverageParams& p = {});

/// E_N = sum_i (1 - a_i)^N, a_i the area fraction of bin i.
double expected_empty_bins(std::size_t n, const CoverageParams& p = {});

/// ROC of the empty-bin indicator (docs/studies/calibration.md#roc-tuning): a subset is flagged
/// when empty >= t (the check passes iff empty < t), the positives are the subsets whose fit missed
/// the target.
struct CoverageRoc {
  std::size_t n_pos = 0, n_neg = 0;
  double auc = NAN;        ///< P(empty_pos > empty_neg) + P(tie)/2; NaN without both classes
  double threshold = NAN;  ///< Youden-optimal t (max TPR - FPR; ties: the largest t, fewest refusals)
  double tpr = NAN, fpr = NAN;  ///< at that threshold
  /// (t, TPR, FPR) at every distinct score, descending t, then t = +inf (0, 0) omitted.
  std::vector<std::array<double, 3>> curve;
};
CoverageRoc coverage_roc(const std::vector<double>& empty, const std::vector<bool>& positive);

}  // namespace imubench
