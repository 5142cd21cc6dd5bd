// The adaptive 1-D filters on rig recordings whose integrated gyro angle drifts downwards (issue 19):
// time-reversed copies of the present recordings (gyro negated, so the reversed recording is the
// same motion played backwards and its gyro drift changes sign). Reversed, recording 12 drifts to
// −527°, 02 to −344°, the range of the rig recordings that broke the adaptive rows while their
// offset was fixed at 300° (adaptive_filter.hpp, `offset_rule`). Every adaptive row of
// orient_real.toml, and lms / lms_r on the thesis's lms grid (mnlms's μ grid), is scored at its best
// grid point as the config scores it, against the KF row at its best grid point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "algorithms/core/conventions.hpp"
#include "algorithms/fusion/limb_common.hpp"
#include "experiments/datasets/dataset.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/study_factory.hpp"
#include "support/test_support.hpp"

using namespace imubench;
namespace eng = imubench::engine;

namespace {

/// The recording played backwards: sample k of the copy is sample n−1−k, the gyro negated.
ImuSeries reversed(const ImuSeries& s) {
  ImuSeries r = s;
  const std::size_t n = s.size();
  for (std::size_t k = 0; k < n; ++k) {
    r.acc_b[k] = s.acc_b[n - 1 - k];
    r.gyr_b[k] = -s.gyr_b[n - 1 - k];
    if (s.has_mag) r.mag_b[k] = s.mag_b[n - 1 - k];
    r.truth->angle_rad[k] = s.truth->angle_rad[n - 1 - k];
    r.truth->angle_rate_rad_s[k] = -s.truth->angle_rate_rad_s[n - 1 - k];
    r.truth->intensity[k] = s.truth->intensity[n - 1 - k];
    r.truth->active[k] = s.truth->active[n - 1 - k];
  }
  r.source = s.source + " reversed";
  return r;
}

/// min over k of the integrated gyro angle θg (deg, from the first accelerometer angle), as the
/// adaptive filters integrate it.
double min_gyro_angle_deg(const ImuSeries& s) {
  double th = limb_projection_deg(s.acc_b[0], LimbConvention::rig), lo = th;
  for (std::size_t k = 0; k < s.size(); ++k) {
    th += limb_rate_dps(s.gyr_b[k], LimbConvention::rig) * s.dt(k);
    lo = std::min(lo, th);
  }
  return lo;
}

/// The lms rows the rig configs do not have: orient_real's MNLMS entry with the algorithm swapped
/// (the thesis's lms grid is mnlms's).
eng::AlgorithmEntry lms_row(const eng::AlgorithmEntry& mnlms, const std::string& name, const std::string& label) {
  eng::AlgorithmEntry e = mnlms;
  e.name = name;
  e.label = label;
  return e;
}

}  // namespace

TEST(AdaptiveDriftData, EveryAdaptiveRowStaysWithin4xOfKfOnDownwardDrift) {
  IMUBENCH_REQUIRE_DATA("wagyromag-rig/pitch_fast_slow_12.csv");
  const auto cfg = eng::load_config(std::string(IMUBENCH_SOURCE_DIR) + "/experiments/configs/thesis/orient_real.toml");
  const auto study = eng::make_orientation_study(cfg);
  std::vector<std::size_t> rows;  // indices into cfg.algorithms: the adaptive rows, then KF
  std::vector<eng::AlgorithmEntry> extra;
  std::size_t kf = cfg.algorithms.size();
  for (std::size_t a = 0; a < cfg.algorithms.size(); ++a) {
    const auto& e = cfg.algorithms[a];
    const std::string base = e.name.substr(0, e.name.size() - (e.name.size() > 2 && e.name.ends_with("_r") ? 2 : 0));
    if (base == "nlms" || base == "mnlms" || base == "rls" || base == "hrls" || base == "qrdrls") rows.push_back(a);
    if (e.label == "KF") kf = a;
    if (e.name == "mnlms") extra.push_back(lms_row(e, "lms", "LMS"));
    if (e.name == "mnlms_r") extra.push_back(lms_row(e, "lms_r", "LMS(R)"));
  }
  ASSERT_EQ(rows.size(), 10u);
  ASSERT_EQ(extra.size(), 2u);
  ASSERT_LT(kf, cfg.algorithms.size());
  const auto best = [&](const eng::SourceItem& it, std::size_t a, const eng::AlgorithmEntry& e) {
    double b = INFINITY;
    for (std::size_t g = 0; g < e.grid_size(); ++g) {
      const auto ev = study->evaluate(it, a, e, e.grid_point(g));
      const double v = ev.value(cfg.metric);
      if (!ev.status.is_failed() && std::isfinite(v)) b = std::min(b, v);
    }
    return b;
  };
  const auto rig = datasets::make_dataset("wagyromag_rig");
  double worst = 0.0, lowest = INFINITY;
  for (const std::string id : {"pitch_fast_slow_02", "pitch_fast_slow_12"}) {
    eng::SourceItem it;
    it.id = id + "_reversed";
    it.sets.push_back(reversed(rig->load(id).series));
    const double drift = min_gyro_angle_deg(it.sets[0]);
    lowest = std::min(lowest, drift);
    const double k = best(it, kf, cfg.algorithms[kf]);
    std::printf("%s: min gyro angle %.0f deg, KF %.3f deg\n", it.id.c_str(), drift, k);
    auto check = [&](std::size_t a, const eng::AlgorithmEntry& e) {
      const double v = best(it, a, e);
      std::printf("  %-10s %8.3f deg  %.2fx KF\n", e.label.c_str(), v, v / k);
      worst = std::max(worst, v / k);
      EXPECT_LE(v, 4.0 * k) << e.label << " on " << it.id;
    };
    for (std::size_t a : rows) check(a, cfg.algorithms[a]);
    for (const auto& e : extra) check(kf, e);  // the index only names the row in messages
    // The root cause: with the offset fixed at 300, θg + offset crosses zero and NLMS breaks.
    eng::AlgorithmEntry fixed = cfg.algorithms[rows[0]];
    for (auto& ps : fixed.points) ps["offset_rule"] = std::string("fixed");
    const double v = best(it, rows[0], fixed);
    std::printf("  %s with offset_rule = fixed: %.3f deg  %.2fx KF\n", fixed.label.c_str(), v, v / k);
    EXPECT_GT(v, 10.0 * k) << fixed.label << " (fixed offset) on " << it.id;
  }
  std::printf("worst ratio %.2f, lowest gyro angle %.0f deg\n", worst, lowest);
  EXPECT_LT(lowest, -500.0);  // the copy drifts as far as the issue asks
}
