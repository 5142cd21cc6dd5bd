// The fsd/ltsd inner loops give the same bits at every instruction-set level this CPU runs
// (detection_kernels.hpp): what keeps a study's bytes independent of the machine it runs on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "algorithms/detection/detection_kernels.hpp"

using namespace imubench::detection;

namespace {
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(DetectionKernels, EveryIsaGivesTheSameBits) {
  const auto variants = detection_kernel_variants();
  ASSERT_FALSE(variants.empty());
  EXPECT_EQ(&detection_kernels(), variants.back());
  std::mt19937 rng(5);
  std::lognormal_distribution<float> pos(0.0f, 3.0f);  // spans many binades, as spectra do
  std::normal_distribution<double> z(0.0, 10.0);
  for (const std::size_t n : {1u, 7u, 8u, 15u, 16u, 31u, 33u, 64u, 255u, 256u, 257u, 1000u}) {
    std::vector<float> e(n), inv(n), noise(n), x(n);
    std::vector<double> c(2 * n);
    for (std::size_t l = 0; l < n; ++l) e[l] = pos(rng), inv[l] = pos(rng), noise[l] = pos(rng), x[l] = pos(rng);
    for (auto& v : c) v = z(rng);
    noise[n / 2] = 0.0f;  // the floor applies
    const DetectionKernels& base = *variants.front();
    const float s0 = base.sum_sq_ratio(e.data(), inv.data(), n);
    std::vector<float> inv0(n), noise0 = noise, max0(n), mag0(n);
    base.inverse_floored(noise.data(), 1e-3f, inv0.data(), n);
    const float m0 = base.update_noise(noise0.data(), x.data(), 0.98f, 0.02f, n);
    base.max_rows(e.data(), x.data(), max0.data(), n);
    base.magnitudes(c.data(), mag0.data(), n);
    for (const DetectionKernels* k : variants) {
      SCOPED_TRACE(std::string(k->isa) + " n=" + std::to_string(n));
      EXPECT_TRUE(same_bits(k->sum_sq_ratio(e.data(), inv.data(), n), s0));
      std::vector<float> inv1(n), noise1 = noise, max1(n), mag1(n);
      k->inverse_floored(noise.data(), 1e-3f, inv1.data(), n);
      EXPECT_TRUE(same_bits(k->update_noise(noise1.data(), x.data(), 0.98f, 0.02f, n), m0));
      k->max_rows(e.data(), x.data(), max1.data(), n);
      k->magnitudes(c.data(), mag1.data(), n);
      EXPECT_EQ(0, std::memcmp(inv1.data(), inv0.data(), n * sizeof(float)));
      EXPECT_EQ(0, std::memcmp(noise1.data(), noise0.data(), n * sizeof(float)));
      EXPECT_EQ(0, std::memcmp(max1.data(), max0.data(), n * sizeof(float)));
      EXPECT_EQ(0, std::memcmp(mag1.data(), mag0.data(), n * sizeof(float)));
    }
  }
}

// The reduction order is the documented one: eight lanes (l mod 8), the tail, then the lanes.
TEST(DetectionKernels, SumOfSquaredRatiosFollowsItsLaneOrderExactly) {
  std::mt19937 rng(9);
  std::lognormal_distribution<float> pos(0.0f, 2.0f);
  const std::size_t n = 21;
  std::vector<float> e(n), inv(n);
  for (std::size_t l = 0; l < n; ++l) e[l] = pos(rng), inv[l] = pos(rng);
  float lane[8] = {};
  for (std::size_t l = 0; l < 16; ++l) lane[l % 8] += (e[l] * inv[l]) * (e[l] * inv[l]);
  float expect = 0.0f;
  for (std::size_t l = 16; l < n; ++l) expect += e[l] * inv[l] * e[l] * inv[l];
  for (float v : lane) expect += v;
  for (const DetectionKernels* k : detection_kernel_variants())
    EXPECT_TRUE(same_bits(k->sum_sq_ratio(e.data(), inv.data(), n), expect)) << k->isa;
}
