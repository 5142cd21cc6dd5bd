#include "algorithms/core/detector.hpp"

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
  const std::size_t n = score.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
  std::vector<double> sorted(n);
  std::vector<std::uint32_t> pos_below(n + 1, 0);  // positives among the first i sorted samples
  for (std::size_t i = 0; i < n; ++i) {
    sorted[i] = score[order[i]];
    pos_below[i + 1] = pos_below[i] + (reference[order[i]] ? 1u : 0u);
  }
  const std::uint32_t pos = pos_below[n], neg = static_cast<std::uint32_t>(n) - pos;
  std::vector<Confusion> out;
  out.reserve(thresholds.size());
  for (double th : thresholds) {
    // samples with score <= th are predicted rest
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(sorted.begin(), sorted.end(), th) - sorted.begin());
    Confusion c;
    c.fn = pos_below[k];
    c.tn = static_cast<std::uint32_t>(k) - c.fn;
    c.tp = pos - c.fn;
    c.fp = neg - c.tn;
    out.push_back(c);
  }
  return out;
}

}  // namespace imubench
