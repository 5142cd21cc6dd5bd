// Registry-looped behavioural test on the synthesizer's daily_activity scenario
// (docs/studies/detection.md#synthetic-signals: 40 Hz, 60 s, thesis_white noise): with default
// non-threshold parameters and the per-signal best threshold, every detector separates rest from
// activity on 8 signals. The bounds are below the thesis's per-signal optima (which also tune the
// window), so they test that the detectors work on realistic activity mixes, not the study's
// numbers. Inputs on |a| alone (amd, and the proposals with input = acc) cannot see the rotations
// of sit-stand / lie-down, whose |a| barely changes, hence the lower common bound; a detector's
// best input must reach the bound its descriptor states (TestHints::min_daily_accuracy).
#include <gtest/gtest.h>

#include <cstdio>

#include <toml++/toml.h>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "synth/synth.hpp"

namespace imubench {
namespace {

const std::vector<ImuSeries>& signals() {
  static const std::vector<ImuSeries> all = [] {
    const toml::table t = toml::parse(std::string_view("[source]\nkind = \"synth\"\nscenario = \"daily_activity\"\n"),
                                      std::string_view("test.toml"));
    const auto sc = synth::Scenario::from_toml(*t["source"].as_table(), nullptr, "test.toml");
    std::vector<ImuSeries> v;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) v.push_back(sc.generate(1000 + seed, 77).series);
    return v;
  }();
  return all;
}

double optimum_accuracy(const MotionDetector& det, const ImuSeries& s) {
  const auto& ref = s.truth->active;
  const auto cache = det.prepare(s);
  if (!det.threshold_dependent()) return best_threshold(cache->score_at(det.threshold()), ref).accuracy;
  std::vector<double> th;
  for (double t = 0; t <= 28; t += 0.5) th.push_back(t);
  double best = 0;
  for (const auto& c : cache->sweep(ref, th)) best = std::max(best, accuracy(c));
  return best;
}

TEST(SynthBehaviour, EveryDetectorSeparatesRestOnDailyActivity) {
  ASSERT_EQ(signals().size(), 8u);
  for (const auto& s : signals()) {
    ASSERT_TRUE(s.truth.has_value());
    ASSERT_EQ(s.truth->active.size(), s.size());
  }
  for (const AlgorithmInfo* a : algorithms_of(Family::detector)) {
    std::vector<std::string> inputs{""};
    for (const auto& p : a->params)
      if (p.name == "input") inputs = {"acc", "sum", "prod"};
    double best = 0;
    for (const auto& in : inputs) {
      ParamSet ps;
      if (!in.empty()) ps["input"] = in;
      const auto det = make_detector(a->name, ps);
      double sum = 0;
      for (const auto& s : signals()) sum += optimum_accuracy(*det, s);
      const double mean = sum / static_cast<double>(signals().size());
      std::printf("[daily_activity] %-6s %-5s mean per-signal best-threshold accuracy %.4f\n", a->name.c_str(), in.c_str(), mean);
      EXPECT_GE(mean, 0.70) << a->name << " " << in;
      best = std::max(best, mean);
    }
    EXPECT_GE(best, a->descriptor.tests.min_daily_accuracy) << a->name << " (its best input)";
  }
}

}  // namespace
}  // namespace imubench
