// The spectral detectors' real FFT (algorithms/detection/real_fft.hpp) against the direct DFT:
// power-of-two sizes (with and without the zero padding the detectors use) and the fallback for
// other even sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/detection/real_fft.hpp"

using imubench::detection::RealFft;

namespace {

// Worst |X - DFT| over the bins, relative to the largest |DFT|.
double worst_error(std::size_t n, std::size_t nonzero, unsigned seed) {
  std::vector<double> x(n, 0.0);
  unsigned s = seed;
  for (std::size_t j = 0; j < nonzero; ++j) {
    s = s * 1103515245u + 12345u;
    x[j] = static_cast<double>(s >> 8) / 16777216.0 - 0.5;
  }
  std::vector<double> out(n);
  RealFft fft(n);
  fft.forward(x.data(), out.data());
  double worst = 0.0, scale = 0.0;
  std::vector<double> re(n / 2), im(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    long double r = 0, i = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const long double a = -2.0L * imubench::kPi * static_cast<long double>((j * k) % n) / static_cast<long double>(n);
      r += x[j] * std::cos(a);
      i += x[j] * std::sin(a);
    }
    re[k] = static_cast<double>(r);
    im[k] = static_cast<double>(i);
    scale = std::max(scale, std::hypot(re[k], im[k]));
  }
  for (std::size_t k = 0; k < n / 2; ++k) worst = std::max({worst, std::abs(out[2 * k] - re[k]), std::abs(out[2 * k + 1] - im[k])});
  return worst / scale;
}

}  // namespace

TEST(RealFft, EqualsTheDirectDftTo1e14) {
  for (std::size_t n : {2u, 4u, 8u, 16u, 64u, 256u, 512u, 1024u})
    for (std::size_t nonzero : {std::size_t{1}, std::size_t{3}, n / 4 + 1, n})
      EXPECT_LT(worst_error(n, std::min(nonzero, n), static_cast<unsigned>(n + nonzero)), 1e-14) << "n " << n << " nonzero " << nonzero;
}

TEST(RealFft, OtherEvenSizesUseTheFallback) {
  for (std::size_t n : {6u, 10u, 500u}) EXPECT_LT(worst_error(n, n / 2, 7u), 1e-14) << n;
  EXPECT_THROW(RealFft(7), std::invalid_argument);
}

TEST(RealFft, PrunedStagesEqualTheUnprunedTransform) {
  // The pruned stages skip only butterflies whose inputs are zero; a 1e-300 last value turns the
  // pruning off and changes the spectrum by no more than its own size.
  std::vector<double> x(512, 0.0), tail(512, 0.0), a(512), b(512);
  for (std::size_t j = 0; j < 20; ++j) x[j] = std::sin(0.3 * static_cast<double>(j)) + 1.0;
  tail = x;
  tail[511] = 1e-300;
  RealFft fft(512);
  fft.forward(x.data(), a.data());
  fft.forward(tail.data(), b.data());
  double worst = 0.0;
  for (std::size_t k = 0; k < 512; ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  EXPECT_LT(worst, 1e-15);
}
