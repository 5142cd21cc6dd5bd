#include "algorithms/core/detector.hpp"

#include "algorithms/core/detection_metrics.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace imubench {

DetectorOutput MotionDetector::run(const ImuSeries& series) const {
  DetectorOutput out;
  out.score = score(series);
  const double th = threshold();
  out.active.resize(out.score.size());
  for (std::size_t i = 0; i < out.score.size(); ++i) out.active[i] = out.score[i] > th ? 1 : 0;
  return out;
}

std::vector<Confusion> MotionDetector::sweep(const ImuSeries& series, const std::vector<std::uint8_t>& reference,
                                             const std::vector<double>& thresholds) const {
  return sorted_sweep(score(series), reference, thresholds);
}

namespace {

class StoredScore final : public ScoreCache {
 public:
  explicit StoredScore(std::vector<double> s) : score_(std::move(s)) {}
  std::vector<double> score_at(double) const override { return score_; }
  std::vector<Confusion> sweep(const std::vector<std::uint8_t>& reference,
                               const std::vector<double>& thresholds) const override {
    return sorted_sweep(score_, reference, thresholds);
  }

 private:
  std::vector<double> score_;
};

}  // namespace

std::unique_ptr<ScoreCache> MotionDetector::prepare(const ImuSeries& series) const {
  return std::make_unique<StoredScore>(score(series));
}

std::vector<Confusion> sorted_sweep(const std::vector<double>& score, const std::vector<std::uint8_t>& reference,
                                    const std::vector<double>& thresholds) {
  if (score.size() != reference.size()) throw std::invalid_argument("sorted_sweep: score and reference lengths differ");
  return RankedScore(score, reference).counts(thresholds);
}

}  // namespace imubench
