// detection_metrics (docs/studies/detection.md#metrics, #exact-per-signal-sweep) on hand-computed
// confusion tables, and the exact sweep against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algorithms/core/detection_metrics.hpp"

namespace imubench {
namespace {

TEST(Metrics, HandComputedTableTo1e12) {
  Confusion c;
  c.tp = 40;
  c.tn = 45;
  c.fp = 5;
  c.fn = 10;
  EXPECT_NEAR(accuracy(c), 0.85, 1e-12);
  EXPECT_NEAR(tpr(c), 0.8, 1e-12);
  EXPECT_NEAR(fpr(c), 0.1, 1e-12);
  EXPECT_NEAR(f1(c), 80.0 / 95.0, 1e-12);
  // phi = (40*45 - 5*10) / sqrt(45 * 50 * 50 * 55)
  EXPECT_NEAR(correlation(c), 1750.0 / std::sqrt(45.0 * 50 * 50 * 55), 1e-12);
}

TEST(Metrics, CorrelationIsNanWhenConstant) {
  Confusion all_active;
  all_active.tp = 10;
  all_active.fp = 5;
  EXPECT_TRUE(std::isnan(correlation(all_active)));
  Confusion no_pos;
  no_pos.tn = 10;
  no_pos.fp = 2;
  EXPECT_TRUE(std::isnan(correlation(no_pos)));
  EXPECT_TRUE(std::isnan(tpr(no_pos)));
}

TEST(Metrics, ConfusionCountsMarker) {
  const auto c = confusion({1, 1, 0, 0, 1}, {1, 0, 0, 1, 1});
  EXPECT_EQ(c.tp, 2u);
  EXPECT_EQ(c.fp, 1u);
  EXPECT_EQ(c.tn, 1u);
  EXPECT_EQ(c.fn, 1u);
}

TEST(Metrics, MannWhitneyAucWithTiesTo1e12) {
  // positives {3, 2, 2}, negatives {1, 2}: pairs (pos > neg) = 3*1 + ... count by hand:
  // 3>1, 3>2; 2>1, 2=2 (1/2); 2>1, 2=2 (1/2) -> 5 of 6.
  const std::vector<double> s{3, 2, 2, 1, 2};
  const std::vector<std::uint8_t> r{1, 1, 1, 0, 0};
  EXPECT_NEAR(auc_mann_whitney(s, r), 5.0 / 6.0, 1e-12);
  EXPECT_TRUE(std::isnan(auc_mann_whitney({1, 2}, {1, 1})));
}

TEST(Metrics, TrapezoidAucOfAPerfectAndAChanceRoc) {
  Confusion perfect;
  perfect.tp = 10;
  perfect.tn = 10;
  EXPECT_NEAR(auc_trapezoid({perfect}), 1.0, 1e-12);
  Confusion half;
  half.tp = 5;
  half.fn = 5;
  half.fp = 5;
  half.tn = 5;
  EXPECT_NEAR(auc_trapezoid({half}), 0.5, 1e-12);
}

TEST(Metrics, ExactSweepEqualsBruteForce) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng() % 60;
    std::vector<double> s(n);
    std::vector<std::uint8_t> r(n);
    for (std::size_t k = 0; k < n; ++k) {
      s[k] = static_cast<double>(rng() % 12) * 0.5;  // many ties
      r[k] = (rng() % 3 == 0) != (s[k] > 3.0) ? 1 : 0;
    }
    const auto best = best_threshold(s, r);
    // Brute force: every threshold candidate among values and beyond the ends.
    std::vector<double> cand{-1e9};
    for (double v : s) cand.push_back(v);
    std::sort(cand.begin(), cand.end());
    std::size_t best_correct = 0;
    double best_t = 0;
    bool first = true;
    for (double t : cand) {
      std::size_t correct = 0;
      for (std::size_t k = 0; k < n; ++k) correct += (s[k] > t) == (r[k] != 0);
      if (first || correct > best_correct) {
        best_correct = correct;
        best_t = t;
        first = false;
      }
    }
    ASSERT_NEAR(best.accuracy, static_cast<double>(best_correct) / static_cast<double>(n), 1e-12) << trial;
    // The chosen threshold reproduces the reported counts, and lies in the lowest best interval.
    std::vector<std::uint8_t> act(n);
    for (std::size_t k = 0; k < n; ++k) act[k] = s[k] > best.threshold;
    const auto c = confusion(act, r);
    ASSERT_EQ(c.tp, best.counts.tp);
    ASSERT_EQ(c.tn, best.counts.tn);
    ASSERT_EQ(c.fp, best.counts.fp);
    ASSERT_EQ(c.fn, best.counts.fn);
    // brute force's first best candidate t is the lower end of the lowest best interval
    if (best_t > -1e9) ASSERT_EQ(best.lower, best_t) << trial;
    else ASSERT_TRUE(std::isinf(best.lower));
  }
}

TEST(Metrics, RankedScoreOfLongSignedScoresMatchesDirectCounts) {
  // Long enough for the radix sort (>= 512 per class): negatives, both zeros, ties, a wide range, inf.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  const std::size_t n = 5000;
  std::vector<double> s(n);
  std::vector<std::uint8_t> r(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = nd(rng);
    switch (rng() % 6) {
      case 0: s[k] = std::round(u * 4.0) / 4.0; break;             // ties
      case 1: s[k] = (rng() % 2 ? -0.0 : 0.0); break;                // signed zeros
      case 2: s[k] = u * 1e-300; break;                              // tiny
      case 3: s[k] = u * 1e12; break;                                // large
      case 4: s[k] = k % 997 == 0 ? -INFINITY : u; break;
      default: s[k] = k % 991 == 0 ? INFINITY : u * 3.0;
    }
    r[k] = (s[k] > 0.1) != (rng() % 5 == 0) ? 1 : 0;
  }
  const RankedScore ranked(s, r);
  std::vector<double> th{-INFINITY, -1e12, -1.0, -1e-300, -0.0, 0.0, 1e-300, 0.25, 0.5, 1.0, 1e12, INFINITY};
  for (double v : s) th.push_back(v);
  const auto out = ranked.counts(th);
  std::size_t best_correct = 0;
  for (std::size_t i = 0; i < th.size(); ++i) {
    std::vector<std::uint8_t> a(n);
    for (std::size_t k = 0; k < n; ++k) a[k] = s[k] > th[i];
    const auto c = confusion(a, r);
    ASSERT_EQ(out[i].tp, c.tp) << th[i];
    ASSERT_EQ(out[i].tn, c.tn) << th[i];
    ASSERT_EQ(out[i].fp, c.fp) << th[i];
    ASSERT_EQ(out[i].fn, c.fn) << th[i];
    best_correct = std::max<std::size_t>(best_correct, c.tp + c.tn);
  }
  // The exact sweep's best accuracy is the best over every cut (the thresholds above include one per value).
  EXPECT_NEAR(ranked.best().accuracy, static_cast<double>(best_correct) / static_cast<double>(n), 1e-12);
  // Mann-Whitney by brute force over every (active, rest) pair, ties counting one half.
  double wins = 0.0, pairs = 0.0;
  for (std::size_t p = 0; p < n; ++p)
    if (r[p])
      for (std::size_t q = 0; q < n; ++q)
        if (!r[q]) {
          wins += s[p] > s[q] ? 1.0 : s[p] == s[q] ? 0.5 : 0.0;
          pairs += 1.0;
        }
  EXPECT_NEAR(ranked.auc(), wins / pairs, 1e-12);
}

TEST(Metrics, SortedSweepMatchesDirectCounts) {
  const std::vector<double> s{0.1, 0.5, 0.5, 0.9, 0.2, 0.7};
  const std::vector<std::uint8_t> r{0, 1, 0, 1, 0, 1};
  const std::vector<double> th{-1, 0.1, 0.3, 0.5, 0.8, 2};
  const auto out = sorted_sweep(s, r, th);
  for (std::size_t i = 0; i < th.size(); ++i) {
    std::vector<std::uint8_t> a(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) a[k] = s[k] > th[i];
    const auto c = confusion(a, r);
    EXPECT_EQ(out[i].tp, c.tp);
    EXPECT_EQ(out[i].tn, c.tn);
  }
}

}  // namespace
}  // namespace imubench
