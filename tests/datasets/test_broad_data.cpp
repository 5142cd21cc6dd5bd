// BROAD loader on the 9 real trials: shapes, rate, units (|acc| ≈ g at rest, |mag| in µT range),
// quaternion truth with NaN gaps kept, movement flags, trials.json groups.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiments/datasets/dataset.hpp"
#include "support/test_support.hpp"

namespace ds = imubench::datasets;

TEST(BroadData, NineTrialsWithTruthAndGroups) {
  IMUBENCH_REQUIRE_DATA("broad/trials.json");
  const auto d = ds::make_dataset("broad");
  const auto ids = d->recordings();
  ASSERT_EQ(ids.size(), 9u);
  for (const auto& id : ids) {
    const auto r = d->load(id);
    const auto& s = r.series;
    EXPECT_NEAR(s.fs_hz, 285.714, 1e-3) << id;
    const double dur = static_cast<double>(s.size()) / s.fs_hz;
    EXPECT_GE(dur, 160.0) << id;
    EXPECT_LE(dur, 215.0) << id;
    ASSERT_TRUE(s.truth.has_value());
    ASSERT_EQ(s.truth->q_eb.size(), s.size());
    ASSERT_EQ(s.truth->active.size(), s.size());
    const auto moving = std::count(s.truth->active.begin(), s.truth->active.end(), 1);
    EXPECT_GT(moving, 0) << id;
    EXPECT_LT(moving, static_cast<long>(s.size())) << id;
    EXPECT_EQ(s.truth->active[0], 0) << id;  // every trial starts at rest
    double an = 0, mn = 0;
    for (std::size_t k = 0; k < 200; ++k) an += s.acc_b[k].norm() / 200, mn += s.mag_b[k].norm() / 200;
    EXPECT_NEAR(an, 9.81, 0.15) << id;
    EXPECT_GT(mn, 20.0) << id;
    EXPECT_LT(mn, 120.0) << id;
    std::size_t finite_q = 0;
    for (const auto& q : s.truth->q_eb)
      if (std::isfinite(q.w())) {
        ++finite_q;
        EXPECT_NEAR(q.norm(), 1.0, 1e-3);
      }
    EXPECT_GT(finite_q, s.size() / 2) << id;
    EXPECT_EQ(r.attributes.at("all_trials"), "1") << id;
    const bool disturbed = id.find("_disturbed_") != std::string::npos;
    EXPECT_EQ(r.attributes.at("disturbed"), disturbed ? "1" : "0") << id;
    std::printf("%s: N=%zu fs=%.3f moving=%.3f quat_nan=%.0f |acc|rest=%.3f |mag|rest=%.1f groups=%s\n", id.c_str(), s.size(), s.fs_hz,
                r.scalars.at("moving_fraction"), r.scalars.at("quat_nan_samples"), an, mn, r.attributes.at("groups").c_str());
  }
  const auto wb = d->load("04_undisturbed_slow_rotation_with_breaks_A");
  EXPECT_EQ(wb.attributes.at("breaks"), "with_breaks");
  EXPECT_EQ(wb.attributes.at("motion"), "rotation");
}
