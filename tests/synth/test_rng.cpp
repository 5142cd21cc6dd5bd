#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "experiments/engine/seeds.hpp"
#include "synth/rng.hpp"

namespace imubench::synth {
namespace {

TEST(SynthRng, PhiloxMatchesRandom123KnownAnswers) {
  EXPECT_EQ(philox4x32_10({0, 0, 0, 0}, {0, 0}), (PhiloxCounter{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}));
  EXPECT_EQ(philox4x32_10({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}, {0xffffffffu, 0xffffffffu}),
            (PhiloxCounter{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}));
  EXPECT_EQ(philox4x32_10({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}, {0xa4093822u, 0x299f31d0u}),
            (PhiloxCounter{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}));
}

TEST(SynthRng, DeriveEqualsEngineDerive) {
  for (std::uint64_t s : {0ull, 1ull, 42ull, 0xdeadbeefcafef00dull})
    for (std::uint64_t t : {0ull, 1ull, 7ull, 100ull}) EXPECT_EQ(derive(s, t), engine::derive(s, t));
}

TEST(SynthRng, UniformStrictlyInsideUnitInterval) {
  EXPECT_GT(uniform_from_bits(0), 0.0);
  EXPECT_LT(uniform_from_bits(~0ull), 1.0);
}

TEST(SynthRng, As241QuantileInvertsTheNormalCdfTo1e14) {
  for (double p : {1e-300, 1e-20, 1e-10, 1e-5, 0.01, 0.02425, 0.075, 0.2, 0.5, 0.6, 0.925, 0.975, 0.999, 1 - 1e-12}) {
    const double x = normal_quantile(p);
    const double back = 0.5 * std::erfc(-x / std::sqrt(2.0));
    EXPECT_NEAR(back / p, 1.0, 1e-12) << "p = " << p;
  }
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14);
}

// Property test 3 of docs/synth.md#property-tests for the raw transform: N = 1e6 normals from one
// stream.
TEST(SynthRng, As241NormalsPassMomentAndKsBoundsAt1e6) {
  const std::size_t N = 1000000;
  const CounterRng r(derive(12345, 20));
  std::vector<double> x(N);
  double m = 0;
  for (std::size_t k = 0; k < N; ++k) m += (x[k] = r.normal(k, 0));
  m /= double(N);
  double v = 0, m4 = 0, lag = 0;
  for (std::size_t k = 0; k < N; ++k) {
    const double d = x[k] - m;
    v += d * d;
    m4 += d * d * d * d;
    if (k + 1 < N) lag += d * (x[k + 1] - m);
  }
  v /= double(N);
  m4 /= double(N);
  const double sd = std::sqrt(v), rho = lag / double(N) / v, kurt = m4 / (v * v);
  EXPECT_NEAR(sd, 1.0, 0.005);
  EXPECT_LT(std::fabs(m), 5.0 / std::sqrt(double(N)));
  EXPECT_LT(std::fabs(rho), 5.0 / std::sqrt(double(N)));
  EXPECT_NEAR(kurt, 3.0, 0.05);
  std::sort(x.begin(), x.end());
  double ks = 0;
  for (std::size_t k = 0; k < N; ++k) {
    const double F = 0.5 * std::erfc(-x[k] / std::sqrt(2.0));
    ks = std::max({ks, std::fabs(F - double(k) / double(N)), std::fabs(F - double(k + 1) / double(N))});
  }
  EXPECT_LT(ks, 1.63 / std::sqrt(double(N)));
}

TEST(SynthRng, CounterStreamsAreRandomAccess) {
  const CounterRng r(99);
  const double a = r.normal(1000, 3);
  for (std::uint64_t k = 0; k < 10; ++k) (void)r.normal(k, 0);
  EXPECT_EQ(a, r.normal(1000, 3));
  EXPECT_NE(r.normal(1000, 3), r.normal(1000, 4));
  EXPECT_NE(r.normal(1000, 3), CounterRng(100).normal(1000, 3));
}

}  // namespace
}  // namespace imubench::synth
