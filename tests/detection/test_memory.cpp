// Memory-based detectors mbgtd / mbcd
// (docs/studies/detection.md#memory-based-detectors-mbgtd-and-mbcd, #tests): exact cases and
// the fast forms against brute-force evaluations of the defining formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algorithms/detection/memory_common.hpp"
#include "algorithms/registry.hpp"
#include "detection/detection_signals.hpp"

namespace imubench {
namespace {

using detection::mbcd_olivares2015;
using detection::mbcd_published;
using detection::mbgtd_statistic;
using detection::mbgtd_sum;

std::vector<double> random_walkish(std::size_t n, unsigned seed, double scale = 0.2) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = 1.0 + scale * nd(rng) + (k / 50 % 2 ? 0.5 : 0.0);
  return x;
}

// Brute force of the definitions on the buffer x[s .. s+n-1] (1-based formulas of
// docs/studies/detection.md#memory-based-detectors-mbgtd-and-mbcd).
double brute_mbgtd(const std::vector<double>& x, std::size_t s, std::size_t n, const std::string& norm) {
  auto d = [&](std::size_t p, std::size_t q) { return std::abs(x[s + p - 1] - x[s + q - 1]); };
  double best = 0;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = i + 1; j <= n; ++j) {
      double sum = 0;
      if (norm == "pyshoe") {  // before [1, i], after [j, N]
        for (std::size_t p = 1; p <= i; ++p)
          for (std::size_t q = j; q <= n; ++q) sum += d(p, q);
        best = std::max(best, sum / (static_cast<double>(j - i) * static_cast<double>(n - j + 2)));
        continue;
      }
      for (std::size_t p = i; p <= j - 1; ++p)
        for (std::size_t q = j; q <= n; ++q) sum += d(p, q);
      if (norm == "mean") sum /= static_cast<double>(j - i) * static_cast<double>(n - j + 1);
      best = std::max(best, sum);
    }
  return best;
}

// In long double, whose range keeps the kernel means of small bandwidths (exp(-300)) from underflowing.
double brute_mbcd(const std::vector<double>& x, std::size_t s, std::size_t n, double lambda, bool olivares) {
  std::vector<long double> kernel(n * n);  // w(l, k), 1-based
  for (std::size_t l = 1; l <= n; ++l)
    for (std::size_t k = 1; k <= n; ++k) {
      const long double u = (static_cast<long double>(x[s + l - 1]) - x[s + k - 1]) / lambda;
      kernel[(l - 1) * n + k - 1] = std::exp(-0.5L * u * u);
    }
  auto w = [&](std::size_t l, std::size_t k) { return kernel[(l - 1) * n + k - 1]; };
  auto mean = [&](std::size_t l, std::size_t k0, std::size_t k1) {
    long double m = 0;
    for (std::size_t k = k0; k <= k1; ++k) m += w(l, k);
    return m / static_cast<long double>(k1 - k0 + 1);
  };
  long double best = olivares ? 0.0L : -INFINITY;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = i + 1; j <= n; ++j) {
      long double sum = 0;
      for (std::size_t l = j; l <= n; ++l)
        sum += olivares ? std::log(mean(l, l, n) / mean(l, i, l - 1)) : std::log(mean(l, j, n) / mean(l, i, j - 1));
      best = std::max(best, sum);
    }
  return static_cast<double>(best);
}

TEST(Memory, MbgtdStepAtBufferMiddleIs25To1e12) {
  const std::vector<double> x{0, 0, 0, 0, 0, 1, 1, 1, 1, 1};
  const auto v = mbgtd_sum(x, 10);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0], 25.0, 1e-12);
}

TEST(Memory, ConstantInputScoresZeroTo1e12) {
  const auto s = test::constant_gravity(120, Vec3(0.4, 0.1, 0.8));
  for (const std::string name : {"mbgtd", "mbcd"})
    for (const std::string input : {"acc", "sum", "prod"})
      for (double v : make_detector(name, {{"input", input}})->score(s)) ASSERT_NEAR(v, 0.0, 1e-12) << name;
  for (const std::string norm : {"mean", "pyshoe"})
    for (double v : make_detector("mbgtd", {{"norm", norm}, {"space", "vec3"}})->score(s)) ASSERT_NEAR(v, 0.0, 1e-12);
  for (double v : make_detector("mbcd", {{"form", "olivares2015"}})->score(s)) ASSERT_NEAR(v, 0.0, 1e-12);
}

TEST(Memory, MbgtdSlidingSumEqualsBruteForceTo1e9) {
  const auto x = random_walkish(10000, 5);
  for (std::size_t n = 3; n <= 30; ++n) {
    const auto v = mbgtd_sum(x, n);
    ASSERT_EQ(v.size(), x.size() - n + 1);
    for (std::size_t s = 0; s < v.size(); s += 97) {
      const double b = brute_mbgtd(x, s, n, "sum");
      ASSERT_NEAR(v[s], b, 1e-9 * b) << "N " << n << " s " << s;
    }
    // across the 4096-step restart
    for (std::size_t s = 4090; s < 4100 && s < v.size(); ++s) ASSERT_NEAR(v[s], brute_mbgtd(x, s, n, "sum"), 1e-9 * v[s]);
  }
}

TEST(Memory, MbgtdNormalisedFormsEqualBruteForceTo1e12) {
  const auto x = random_walkish(400, 6);
  for (const std::string norm : {"mean", "pyshoe"})
    for (std::size_t n : {2u, 3u, 5u, 8u, 13u}) {
      const auto v = mbgtd_statistic(x, n, norm == "mean" ? detection::MbgtdNorm::mean : detection::MbgtdNorm::pyshoe);
      for (std::size_t s = 0; s < v.size(); s += 7) ASSERT_NEAR(v[s], brute_mbgtd(x, s, n, norm), 1e-12) << norm << n;
    }
}

TEST(Memory, MbcdFormsEqualBruteForceTo1e9) {
  for (double lambda : {0.05, 1.0, 30.0}) {
    const auto x = random_walkish(300, 8);
    for (std::size_t n : {3u, 6u, 13u, 20u}) {
      const auto p = mbcd_published(x, n, lambda);
      const auto o = mbcd_olivares2015(x, n, lambda);
      for (std::size_t s = 0; s < p.size(); s += 11) {
        const double bp = brute_mbcd(x, s, n, lambda, false), bo = brute_mbcd(x, s, n, lambda, true);
        ASSERT_NEAR(p[s], bp, 1e-9 * (1e-6 + std::abs(bp))) << "lambda " << lambda << " N " << n << " s " << s;
        ASSERT_NEAR(o[s], bo, 1e-9 * (1e-6 + std::abs(bo))) << "lambda " << lambda << " N " << n << " s " << s;
      }
    }
  }
}

TEST(Memory, MbcdPublishedSlidingEqualsBruteForceOverLongSignalsTo1e9) {
  // The published form carries every split pair's denominator across buffers (O(N^2) per buffer):
  // thousands of slides, windows up to the transfer's 5x-scaled ones, bandwidths from underflowing
  // (log-sum-exp pairs) to nearly flat.
  const auto x = random_walkish(3000, 9);
  for (double lambda : {0.02, 0.3, 30.0})
    for (std::size_t n : {2u, 5u, 40u, 100u}) {
      const auto p = mbcd_published(x, n, lambda);
      ASSERT_EQ(p.size(), x.size() - n + 1);
      for (std::size_t s = 0; s < p.size(); s += n > 40 ? 1447 : 331) {  // the brute force is O(N^4)
        const double b = brute_mbcd(x, s, n, lambda, false);
        ASSERT_NEAR(p[s], b, 1e-9 * (1e-6 + std::abs(b))) << "lambda " << lambda << " N " << n << " s " << s;
      }
      const double b = brute_mbcd(x, p.size() - 1, n, lambda, false);
      ASSERT_NEAR(p.back(), b, 1e-9 * (1e-6 + std::abs(b))) << "last buffer, lambda " << lambda << " N " << n;
      // The 2015 form's running products with renormalisation and log-sum-exp terms.
      const auto o = mbcd_olivares2015(x, n, lambda);
      for (std::size_t s = 0; s < o.size(); s += n > 40 ? 1447 : 331) {
        const double bo = brute_mbcd(x, s, n, lambda, true);
        ASSERT_NEAR(o[s], bo, 1e-9 * (1e-6 + std::abs(bo))) << "olivares2015, lambda " << lambda << " N " << n << " s " << s;
      }
    }
}

TEST(Memory, MbcdSmallLambdaStaysFiniteByLogSumExp) {
  // lambda = 1e-3 on values 1 apart: kernel means underflow to 0 in double.
  std::vector<double> x{0, 0, 0, 1, 1, 1, 0, 1};
  for (double v : mbcd_published(x, 6, 1e-3)) EXPECT_TRUE(std::isfinite(v));
  for (double v : mbcd_olivares2015(x, 6, 1e-3)) EXPECT_TRUE(std::isfinite(v));
}

TEST(Memory, AuthorsAlignmentEdges) {
  auto sig = test::rest_motion_rest(40, 1, 1);
  const std::size_t n = 13, len = sig.series.size();
  const auto end = make_detector("mbgtd", {{"align", "authors"}})->score(sig.series);
  for (std::size_t k = 0; k + 1 < n; ++k) EXPECT_EQ(end[k], 0.0);
  const auto py = make_detector("mbgtd", {{"align", "authors"}, {"norm", "pyshoe"}, {"space", "vec3"}})->score(sig.series);
  for (std::size_t k = len - (n - 1); k < len; ++k) EXPECT_EQ(py[k], 1.0);
  const auto ol = make_detector("mbcd", {{"form", "olivares2015"}})->score(sig.series);
  for (std::size_t k = len - (n - 1); k < len; ++k) EXPECT_EQ(ol[k], ol[len - n]);
}

}  // namespace
}  // namespace imubench
