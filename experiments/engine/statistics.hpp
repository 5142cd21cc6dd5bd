// The statistics of the tables and of `imubench compare` (docs/statistics.md): intervals of a mean
// over trials, paired tests against the best row, ranks across methods, and the rank agreement with
// the thesis. Distributions and quadrature come from Boost.Math; what is written here are the
// definitions that combine them, each checked against scipy.stats on fixed vectors
// (tests/stats/test_statistics_scipy.py). Nothing here knows tables or files.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace imubench::engine::stats {

struct Interval {
  double lo = NAN, hi = NAN;
};

/// Quantile q ∈ [0, 1] of sorted values by linear interpolation between order statistics (numpy's
/// default, Hyndman & Fan 1996 type 7); NaN for no values.
double quantile_sorted(const std::vector<double>& sorted, double q);

struct Spread {
  double median = NAN, q1 = NAN, q3 = NAN;  ///< 50 %, 25 % and 75 % quantiles (type 7)
};
Spread median_iqr(std::vector<double> x);

/// Resamples drawn by bootstrap_mean_ci (fixed, so an interval is the same on every machine).
inline constexpr std::size_t kBootstrapResamples = 10000;

/// The `level` bias-corrected and accelerated (BCa) bootstrap interval of the mean (Efron 1987;
/// Efron & Tibshirani 1993 §14.3): `resamples` resamples of x drawn from a SplitMix64 stream seeded
/// with `seed`, the bias from the share of resampled means below the mean, the acceleration from the
/// jackknife, the ends as type-7 quantiles of the resampled means (scipy.stats.bootstrap's default
/// method, with another random stream). One value or none: NaN; identical values: [x, x].
Interval bootstrap_mean_ci(const std::vector<double>& x, std::uint64_t seed, std::size_t resamples = kBootstrapResamples,
                           double level = 0.95);

struct SignedRank {
  double statistic = NAN;  ///< min(R+, R−) over the nonzero differences
  double p = NAN;          ///< two-sided
  std::size_t n = 0;       ///< nonzero differences
  bool exact = false;      ///< p from the exact null distribution
};
/// Two-sided Wilcoxon signed-rank test of paired differences d (Wilcoxon 1945). Zero differences are
/// dropped (Wilcoxon's rule). Exact null distribution (every sign pattern of the ranks 1..n counted)
/// when n ≤ 50 and there are no zeros or tied |d|; otherwise the normal approximation with the tie
/// correction of the variance and no continuity correction — scipy.stats.wilcoxon's `auto` and
/// `approx` (scipy's exact path truncates tied half ranks, so ties go to the approximation here).
/// Every difference zero: p = 1 (no trial tells the two apart).
SignedRank wilcoxon_signed_rank(const std::vector<double>& d);

/// Holm's step-down adjustment (Holm 1979) of p-values, in their order; NaN entries stay NaN and do
/// not count among the hypotheses.
std::vector<double> holm(const std::vector<double>& p);

/// Holm over signed-rank tests, leaving out the tests that have no nonzero difference (two rows
/// equal on every trial are not a hypothesis: their adjusted p is 1 and they do not raise the
/// others'); a test without a p (no paired value) stays NaN.
std::vector<double> holm(const std::vector<SignedRank>& tests);

/// Ranks 1..n of x, ties given their average rank (scipy.stats.rankdata's `average`).
std::vector<double> average_ranks(const std::vector<double>& x);

struct Friedman {
  std::size_t methods = 0, blocks = 0;
  std::vector<double> average_rank;  ///< per method, 1 = best
  double chi2 = NAN, p = NAN;        ///< Friedman's statistic with the tie correction, χ²(k − 1) p-value
  double q_alpha = NAN;              ///< Nemenyi's q_α: the studentized range quantile / √2 (Demšar 2006, Table 5)
  double cd = NAN;                   ///< critical difference q_α √(k(k + 1) / 6N) of the average ranks
};
/// Friedman's test over blocks (trials) of k methods (Friedman 1937; scipy.stats.friedmanchisquare)
/// and the Nemenyi critical difference at `alpha` (Demšar, JMLR 7, 2006). values[b][m]: method m on
/// block b, every value finite; rank 1 goes to the smallest value, or the largest when
/// larger_is_better. Needs k ≥ 2 and at least one block.
Friedman friedman_nemenyi(const std::vector<std::vector<double>>& values, bool larger_is_better, double alpha = 0.05);

/// The p-quantile of the range of k independent standard normal variables (the studentized range
/// with infinite degrees of freedom): the root of k ∫ φ(z) [Φ(z) − Φ(z − q)]^(k−1) dz = p, by
/// Gauss–Kronrod quadrature and TOMS 748 (Boost.Math).
double studentized_range_quantile(double p, std::size_t k);

/// Kendall's τ-b of paired values (ties in either counted; Kendall 1945, scipy.stats.kendalltau's
/// default); NaN for fewer than two pairs or when one side is constant.
double kendall_tau_b(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace imubench::engine::stats
