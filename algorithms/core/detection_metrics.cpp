#include "algorithms/core/detection_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace imubench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
double d(std::uint32_t v) { return static_cast<double>(v); }
}  // namespace

double accuracy(const Confusion& c) {
  const double n = d(c.tp) + d(c.tn) + d(c.fp) + d(c.fn);
  return n > 0 ? (d(c.tp) + d(c.tn)) / n : kNaN;
}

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

namespace {

// Sample order by score (stable, so equal scores keep their order: deterministic).
std::vector<std::size_t> order_by_score(const std::vector<double>& score) {
  std::vector<std::size_t> o(score.size());
  std::iota(o.begin(), o.end(), std::size_t{0});
  std::stable_sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
  return o;
}

}  // namespace

double auc_mann_whitney(const std::vector<double>& score, const std::vector<std::uint8_t>& reference) {
  if (score.size() != reference.size()) throw std::invalid_argument("auc: score and reference lengths differ");
  const auto o = order_by_score(score);
  double neg_below = 0, num = 0, pos = 0, neg = 0;
  for (std::size_t i = 0; i < o.size();) {
    std::size_t j = i;
    double pg = 0, ng = 0;
    while (j < o.size() && score[o[j]] == score[o[i]]) {
      (reference[o[j]] ? pg : ng) += 1;
      ++j;
    }
    num += pg * (neg_below + 0.5 * ng);
    neg_below += ng;
    pos += pg;
    neg += ng;
    i = j;
  }
  return pos > 0 && neg > 0 ? num / (pos * neg) : kNaN;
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

BestThreshold best_threshold(const std::vector<double>& score, const std::vector<std::uint8_t>& reference) {
  if (score.size() != reference.size()) throw std::invalid_argument("best_threshold: score and reference lengths differ");
  BestThreshold best;
  const std::size_t n = score.size();
  if (n == 0) return best;
  const auto o = order_by_score(score);
  std::uint32_t pos = 0;
  for (auto r : reference) pos += r ? 1u : 0u;
  const std::uint32_t neg = static_cast<std::uint32_t>(n) - pos;
  // Distinct values and cumulative counts: cut c (0 .. k) predicts rest for the first c groups.
  std::vector<double> values;
  std::vector<std::uint32_t> pos_below{0}, neg_below{0};
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    std::uint32_t pg = 0, ng = 0;
    while (j < n && score[o[j]] == score[o[i]]) {
      (reference[o[j]] ? pg : ng)++;
      ++j;
    }
    values.push_back(score[o[i]]);
    pos_below.push_back(pos_below.back() + pg);
    neg_below.push_back(neg_below.back() + ng);
    i = j;
  }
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

}  // namespace imubench
