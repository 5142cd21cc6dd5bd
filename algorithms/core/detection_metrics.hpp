// Metrics of the detection study (docs/studies/detection.md#metrics), positive = active (reference
// 1): accuracy (the thesis's "Precisión"), correlation (Pearson between binary marker and reference
// = phi = MCC, NaN when either is constant), TPR, FPR, F1, Mann-Whitney ROC AUC (ties count 1/2),
// trapezoidal AUC over evaluated thresholds (threshold-dependent fsd/ltsd), and the exact
// per-signal best-threshold sweep.
#pragma once

#include <cstdint>
#include <vector>

#include <limits>

#include "algorithms/core/detector.hpp"

namespace imubench {

/// (TP+TN)/n; NaN for no samples. Inline: the summary evaluates it per (cell, threshold, signal).
inline double accuracy(const Confusion& c) {
  const double n = static_cast<double>(c.tp) + static_cast<double>(c.tn) + static_cast<double>(c.fp) + static_cast<double>(c.fn);
  return n > 0 ? (static_cast<double>(c.tp) + static_cast<double>(c.tn)) / n : std::numeric_limits<double>::quiet_NaN();
}
/// phi coefficient; NaN when a marginal is zero (marker or reference constant).
double correlation(const Confusion& c);
/// TP/(TP+FN); NaN without positives.
double tpr(const Confusion& c);
/// FP/(FP+TN); NaN without negatives.
double fpr(const Confusion& c);
/// 2TP/(2TP+FP+FN); NaN when TP+FP+FN = 0.
double f1(const Confusion& c);

struct DetectionMetrics {
  double accuracy, correlation, tpr, fpr, f1;
};
DetectionMetrics detection_metrics(const Confusion& c);

/// Counts of a binary marker against the reference (same length, else std::invalid_argument).
Confusion confusion(const std::vector<std::uint8_t>& active, const std::vector<std::uint8_t>& reference);

/// Mann-Whitney AUC of the score against the reference (P(score_active > score_rest) + 1/2 P(tie));
/// NaN when one class is empty.
double auc_mann_whitney(const std::vector<double>& score, const std::vector<std::uint8_t>& reference);

/// Trapezoidal area under the ROC points (FPR, TPR) of the given confusion tables, completed with
/// (0,0) and (1,1) and sorted by FPR then TPR; NaN when a class is empty.
double auc_trapezoid(const std::vector<Confusion>& roc);

/// Result of the exact sweep: the best cut and its counts.
struct BestThreshold {
  double threshold = 0.0;  ///< midpoint of the best interval (active = score > threshold)
  double lower = 0.0, upper = 0.0;  ///< the interval [lower, upper) of equally good thresholds
  Confusion counts;
  double accuracy = 0.0;
};

/// Exact per-signal sweep (docs/studies/detection.md#exact-per-signal-sweep): sort the score with
/// its labels, evaluate every cut between distinct values (plus all-active and all-rest), keep the
/// maximum accuracy; ties go to the lower threshold interval. Interior cuts give the midpoint of
/// adjacent distinct values; the all-active / all-rest cuts sit half a mean gap (or 0.5 for a
/// constant score) beyond the extremes.
BestThreshold best_threshold(const std::vector<double>& score, const std::vector<std::uint8_t>& reference);

/// A score ranked once against its reference (the sorted scores of the active samples and of the
/// rest samples), so that one sort per (signal, cell) serves the exact sweep, the AUC and the counts
/// at the common thresholds; each gives exactly the numbers of the functions above.
class RankedScore {
 public:
  RankedScore(const std::vector<double>& score, const std::vector<std::uint8_t>& reference);
  /// Confusion counts of (score > t) for each threshold (binary search per threshold).
  std::vector<Confusion> counts(const std::vector<double>& thresholds) const;
  BestThreshold best() const;
  double auc() const;

 private:
  template <class F>
  void groups(F&& f) const;  // f(value, positives, negatives) per distinct value, ascending
  std::vector<double> pos_, neg_;
};

}  // namespace imubench
