// The rls-family kernels at L > 1 run on fixed-length template instances (adaptive_kernels.hpp);
// the run-time-L instance is the reference they must reproduce bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "algorithms/fusion/adaptive_kernels.hpp"

using namespace imubench;

namespace {
// A drifting angle around the authors' 300 deg offset plus noise, as the thesis configs feed it.
std::vector<double> regressor_signal(std::size_t n) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = 300.0 + 20.0 * std::sin(0.015 * static_cast<double>(k)) + 0.01 * k + noise(rng);
  return x;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(AdaptiveKernels, FixedLengthInstancesEqualGenericBitwise) {
  const std::vector<double> x = regressor_signal(3000);
  for (AdaptiveKind kind : {AdaptiveKind::rls, AdaptiveKind::hrls, AdaptiveKind::qrdrls})
    for (std::size_t L = 2; L <= 14; ++L)  // 13, 14: past the fixed instances, generic on both sides
      for (double lambda : {0.9, 0.99, 1.0})
        for (double p0 : {1e-3, 10.0, 1e5}) {
          AdaptiveKernelParams p;
          p.kind = kind, p.L = L, p.lambda = lambda, p.p0 = p0;
          AdaptiveKernel fixed(p);
          p.generic = true;
          AdaptiveKernel generic(p);
          fixed.reset(), generic.reset();
          std::vector<double> u(L, 0.0);
          std::size_t mismatches = 0;
          for (std::size_t k = 0; k < x.size(); ++k) {
            for (std::size_t i = L - 1; i > 0; --i) u[i] = u[i - 1];
            u[0] = x[k];
            const double d = x[k] - 0.01 * static_cast<double>(k);
            mismatches += !same_bits(fixed.step(u.data(), d), generic.step(u.data(), d));
          }
          const std::vector<double> wf = fixed.weights(), wg = generic.weights();
          for (std::size_t i = 0; i < L; ++i) mismatches += !same_bits(wf[i], wg[i]);
          EXPECT_EQ(mismatches, 0u) << "kind " << static_cast<int>(kind) << " L=" << L << " lambda=" << lambda << " p0=" << p0;
        }
}
