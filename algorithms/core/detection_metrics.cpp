#include "algorithms/core/detection_metrics.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace imubench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
double d(std::uint32_t v) { return static_cast<double>(v); }

// Ascending sort of doubles by an LSD radix sort on their order-preserving 64-bit keys (sign bit
// flipped for positives, all bits for negatives), byte by byte, skipping bytes every key shares.
// Each (signal, grid cell) of the study sorts its score once, so this sort is a large part of a
// threshold-free detector's cost; it is ~2-3x a comparison sort at these sizes. Same order as
// std::sort for non-NaN values (-0 sorts before +0, which compare equal).
void sort_scores(std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n < 512) {
    std::sort(v.begin(), v.end());
    return;
  }
  thread_local std::vector<std::uint64_t> a, b;
  a.resize(n);
  b.resize(n);
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  std::uint32_t hist[8][256] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(v[i]);
    const std::uint64_t key = (bits & kSign) != 0 ? ~bits : bits | kSign;
    a[i] = key;
    for (int byte = 0; byte < 8; ++byte) ++hist[byte][(key >> (8 * byte)) & 0xff];
  }
  for (int byte = 0; byte < 8; ++byte) {
    const int shift = 8 * byte;
    if (hist[byte][(a[0] >> shift) & 0xff] == n) continue;  // every key has this byte
    std::uint32_t offset[256];
    std::uint32_t sum = 0;
    for (int k = 0; k < 256; ++k) {
      offset[k] = sum;
      sum += hist[byte][k];
    }
    for (std::size_t i = 0; i < n; ++i) b[offset[(a[i] >> shift) & 0xff]++] = a[i];
    a.swap(b);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = a[i];
    v[i] = std::bit_cast<double>((key & kSign) != 0 ? key & ~kSign : ~key);
  }
}
}  // namespace

double correlation(const Confusion& c) {
  const double a = d(c.tp) + d(c.fp), b = d(c.tp) + d(c.fn), e = d(c.tn) + d(c.fp), f = d(c.tn) + d(c.fn);
  if (a == 0 || b == 0 || e == 0 || f == 0) return kNaN;
  return (d(c.tp) * d(c.tn) - d(c.fp) * d(c.fn)) / std::sqrt(a * b * e * f);
}

double tpr(const Confusion& c) { return c.tp + c.fn > 0 ? d(c.tp) / (d(c.tp) + d(c.fn)) : kNaN; }
double fpr(const Confusion& c) { return c.fp + c.tn > 0 ? d(c.fp) / (d(c.fp) + d(c.tn)) : kNaN; }
double f1(const Confusion& c) {
  const double den = 2 * d(c.tp) + d(c.fp) + d(c.fn);
  return den > 0 ? 2 * d(c.tp) / den : kNaN;
}

DetectionMetrics detection_metrics(const Confusion& c) { return {accuracy(c), correlation(c), tpr(c), fpr(c), f1(c)}; }

Confusion confusion(const std::vector<std::uint8_t>& active, const std::vector<std::uint8_t>& reference) {
  if (active.size() != reference.size()) throw std::invalid_argument("confusion: marker and reference lengths differ");
  Confusion c;
  for (std::size_t k = 0; k < active.size(); ++k) {
    if (reference[k]) (active[k] ? c.tp : c.fn)++;
    else (active[k] ? c.fp : c.tn)++;
  }
  return c;
}

RankedScore::RankedScore(const std::vector<double>& score, const std::vector<std::uint8_t>& reference) {
  if (score.size() != reference.size()) throw std::invalid_argument("detection metrics: score and reference lengths differ");
  std::size_t n_pos = 0;
  for (auto r : reference) n_pos += r ? 1 : 0;
  pos_.reserve(n_pos);
  neg_.reserve(score.size() - n_pos);
  for (std::size_t k = 0; k < score.size(); ++k) (reference[k] ? pos_ : neg_).push_back(score[k]);
  sort_scores(pos_);
  sort_scores(neg_);
}

template <class F>
void RankedScore::groups(F&& f) const {
  std::size_t i = 0, j = 0;
  while (i < pos_.size() || j < neg_.size()) {
    const double v = i == pos_.size() ? neg_[j] : j == neg_.size() ? pos_[i] : std::min(pos_[i], neg_[j]);
    std::uint32_t pg = 0, ng = 0;
    while (i < pos_.size() && pos_[i] == v) ++i, ++pg;
    while (j < neg_.size() && neg_[j] == v) ++j, ++ng;
    if (pg + ng == 0) {  // NaN (never equal to itself): a group of one sample, so the walk ends
      if (i < pos_.size() && std::isnan(pos_[i])) ++i, ++pg;
      else ++j, ++ng;
    }
    f(v, pg, ng);
  }
}

std::vector<Confusion> RankedScore::counts(const std::vector<double>& thresholds) const {
  const auto pos = static_cast<std::uint32_t>(pos_.size()), neg = static_cast<std::uint32_t>(neg_.size());
  std::vector<Confusion> out;
  out.reserve(thresholds.size());
  for (double th : thresholds) {  // samples with score <= th are predicted rest
    Confusion c;
    c.fn = static_cast<std::uint32_t>(std::upper_bound(pos_.begin(), pos_.end(), th) - pos_.begin());
    c.tn = static_cast<std::uint32_t>(std::upper_bound(neg_.begin(), neg_.end(), th) - neg_.begin());
    c.tp = pos - c.fn;
    c.fp = neg - c.tn;
    out.push_back(c);
  }
  return out;
}

double RankedScore::auc() const {
  double neg_below = 0, num = 0;
  groups([&](double, std::uint32_t pg, std::uint32_t ng) {
    num += d(pg) * (neg_below + 0.5 * d(ng));
    neg_below += d(ng);
  });
  const double pos = d(static_cast<std::uint32_t>(pos_.size())), neg = d(static_cast<std::uint32_t>(neg_.size()));
  return pos > 0 && neg > 0 ? num / (pos * neg) : kNaN;
}

BestThreshold RankedScore::best() const {
  BestThreshold best;
  const std::size_t n = pos_.size() + neg_.size();
  if (n == 0) return best;
  const auto pos = static_cast<std::uint32_t>(pos_.size()), neg = static_cast<std::uint32_t>(neg_.size());
  // Distinct values and cumulative counts: cut c (0 .. k) predicts rest for the first c groups.
  std::vector<double> values;
  std::vector<std::uint32_t> pos_below{0}, neg_below{0};
  groups([&](double v, std::uint32_t pg, std::uint32_t ng) {
    values.push_back(v);
    pos_below.push_back(pos_below.back() + pg);
    neg_below.push_back(neg_below.back() + ng);
  });
  const std::size_t k = values.size();
  const double gap = k > 1 ? (values.back() - values.front()) / static_cast<double>(k - 1) : 1.0;
  std::size_t best_cut = 0;
  std::uint32_t best_correct = 0;
  for (std::size_t c = 0; c <= k; ++c) {
    const std::uint32_t correct = neg_below[c] + (pos - pos_below[c]);
    if (c == 0 || correct > best_correct) {
      best_correct = correct;
      best_cut = c;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  best.lower = best_cut == 0 ? -inf : values[best_cut - 1];
  best.upper = best_cut == k ? inf : values[best_cut];
  if (best_cut == 0) best.threshold = values.front() - 0.5 * gap;
  else if (best_cut == k) best.threshold = values.back() + 0.5 * gap;
  else best.threshold = 0.5 * (values[best_cut - 1] + values[best_cut]);
  if (best.threshold >= best.upper) best.threshold = best.lower;  // adjacent doubles: keep the cut
  best.counts.tn = neg_below[best_cut];
  best.counts.fn = pos_below[best_cut];
  best.counts.tp = pos - best.counts.fn;
  best.counts.fp = neg - best.counts.tn;
  best.accuracy = static_cast<double>(best_correct) / static_cast<double>(n);
  return best;
}

double auc_trapezoid(const std::vector<Confusion>& roc) {
  if (roc.empty()) return kNaN;
  std::vector<std::pair<double, double>> pts{{0.0, 0.0}, {1.0, 1.0}};
  for (const auto& c : roc) {
    const double x = fpr(c), y = tpr(c);
    if (std::isnan(x) || std::isnan(y)) return kNaN;
    pts.emplace_back(x, y);
  }
  std::sort(pts.begin(), pts.end());
  double a = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) a += (pts[i].first - pts[i - 1].first) * 0.5 * (pts[i].second + pts[i - 1].second);
  return a;
}

double auc_mann_whitney(const std::vector<double>& score, const std::vector<std::uint8_t>& reference) {
  return RankedScore(score, reference).auc();
}

BestThreshold best_threshold(const std::vector<double>& score, const std::vector<std::uint8_t>& reference) {
  return RankedScore(score, reference).best();
}

}  // namespace imubench
