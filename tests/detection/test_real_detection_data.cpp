// Real-data checks of docs/studies/detection.md#tests (BROAD with breaks, rig): ared and shod
// per-signal optimum accuracy on the BROAD with-breaks trials, ared on the Wagyromag rig (smooth /
// intense reference).
#include <gtest/gtest.h>

#include <cstdio>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/dataset.hpp"
#include "tests/support/test_support.hpp"

namespace imubench {
namespace {

std::vector<std::int64_t> magnitude_grid() {
  std::vector<std::int64_t> g;
  for (std::int64_t w = 2; w <= 30; ++w) g.push_back(w);
  for (std::int64_t w = 32; w <= 60; w += 4) g.push_back(w);
  for (std::int64_t w = 70; w <= 150; w += 10) g.push_back(w);
  return g;
}

// Per-signal optimum over the thesis window grid x the exact threshold sweep.
double optimum_accuracy(const std::string& det, const ImuSeries& s, const std::vector<std::uint8_t>& ref,
                        std::int64_t* best_w = nullptr) {
  double best = 0;
  for (std::int64_t w : magnitude_grid()) {
    const auto score = make_detector(det, {{"window", w}})->score(s);
    const double a = best_threshold(score, ref).accuracy;
    if (a > best) {
      best = a;
      if (best_w) *best_w = w;
    }
  }
  return best;
}

TEST(RealDetectionData, BroadBreaksAredAndShodAbove098) {
  IMUBENCH_REQUIRE_DATA("broad");
  const auto ds = datasets::make_dataset("broad");
  int found = 0;
  for (const auto& id : ds->recordings()) {
    if (id.find("with_breaks") == std::string::npos) continue;
    ++found;
    const auto r = ds->load(id);
    ASSERT_TRUE(r.series.truth.has_value());
    const auto& ref = r.series.truth->active;
    for (const std::string det : {"ared", "shod"}) {
      std::int64_t w = 0;
      const double a = optimum_accuracy(det, r.series, ref, &w);
      std::printf("[broad] %s %s optimum accuracy %.4f at W = %lld\n", id.c_str(), det.c_str(), a, static_cast<long long>(w));
      EXPECT_GE(a, 0.98) << id << " " << det;
    }
  }
  EXPECT_EQ(found, 2);
}

TEST(RealDetectionData, RigAredMeanOptimumAbove092) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig");
  const auto ds = datasets::make_dataset("wagyromag_rig");
  double sum = 0;
  int n = 0;
  for (const auto& id : ds->recordings()) {
    const auto r = ds->load(id);
    ASSERT_TRUE(r.series.truth.has_value());
    // the rig reference: intense (1) vs smooth (0)
    const auto& ref = r.series.truth->intensity.empty() ? r.series.truth->active : r.series.truth->intensity;
    const double a = optimum_accuracy("ared", r.series, ref);
    sum += a;
    ++n;
  }
  ASSERT_EQ(n, 12);
  std::printf("[rig] ared mean per-signal optimum accuracy %.4f\n", sum / n);
  EXPECT_GE(sum / n, 0.92);
}

}  // namespace
}  // namespace imubench
