// Behavioural test over the registry (docs/studies/detection.md#tests, the first item): every
// detector and each of its input / form variants, at default non-threshold parameters but for its
// descriptor's test hints, finds the rest windows of a clean rest - walking-like motion - rest
// signal at 40 Hz.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "detection/detection_signals.hpp"

namespace imubench {
namespace {

struct Variant {
  std::string name;
  ParamSet params;
  std::string label() const {
    std::string s = name;
    for (const auto& [k, v] : params) s += " " + k + "=" + param_value_str(v);
    return s;
  }
};

std::vector<Variant> all_variants() {
  std::vector<Variant> out;
  for (const auto& a : algorithms()) {
    if (a.family != Family::detector) continue;
    std::vector<std::string> inputs{""}, forms{""};
    for (const auto& p : a.params) {
      if (p.name == "input") inputs = p.choices;
      if (p.name == "form") forms = p.choices;
    }
    for (const auto& in : inputs)
      for (const auto& f : forms) {
        Variant v{a.name, a.descriptor.tests.params};
        if (!in.empty()) v.params["input"] = in;
        if (!f.empty()) v.params["form"] = f;
        out.push_back(v);
      }
  }
  return out;
}

std::size_t window_of(const MotionDetector&, const Variant& v) {
  const auto* info = find_algorithm(v.name);
  for (const auto& p : info->params)
    if (p.name == "window") return static_cast<std::size_t>(std::get<std::int64_t>(p.default_value));
  return 40;  // frd: about its low-pass settling time at 40 Hz
}

TEST(Behaviour, EveryDetectorFindsTheRestOfACleanSignal) {
  const auto sig = test::rest_motion_rest();
  const auto variants = all_variants();
  ASSERT_GE(variants.size(), 9u);
  for (const auto& v : variants) {
    SCOPED_TRACE(v.label());
    const auto det = make_detector(v.name, v.params);
    const auto cache = det->prepare(sig.series);
    double auc = 0, best_acc = 0;
    if (det->threshold_dependent()) {
      std::vector<double> th;
      for (double t = 0; t <= 28; t += 0.5) th.push_back(t);
      const auto counts = cache->sweep(sig.active, th);
      auc = auc_trapezoid(counts);
      for (const auto& c : counts) best_acc = std::max(best_acc, accuracy(c));
    } else {
      const auto score = cache->score_at(det->threshold());
      auc = auc_mann_whitney(score, sig.active);
      best_acc = best_threshold(score, sig.active).accuracy;
    }
    EXPECT_GE(auc, 0.95);
    EXPECT_GE(best_acc, find_algorithm(v.name)->descriptor.tests.min_accuracy);
    // Mean score well inside rest below the mean inside activity.
    const auto score = cache->score_at(det->threshold());
    ASSERT_EQ(score.size(), sig.series.size());
    const std::size_t w = window_of(*det, v);
    double rest = 0, act = 0;
    std::size_t nr = 0, na = 0;
    for (std::size_t k = 0; k < score.size(); ++k) {
      bool inside = true;
      for (std::size_t d = 0; d <= w && inside; ++d) {
        if (k + d < score.size() && sig.active[k + d] != sig.active[k]) inside = false;
        if (k >= d && sig.active[k - d] != sig.active[k]) inside = false;
      }
      if (!inside) continue;
      (sig.active[k] ? act : rest) += score[k];
      (sig.active[k] ? na : nr)++;
    }
    ASSERT_GT(nr, 0u);
    ASSERT_GT(na, 0u);
    EXPECT_LT(rest / static_cast<double>(nr), act / static_cast<double>(na));
  }
}

TEST(Behaviour, EverySampleScoredAndFinite) {
  const auto sig = test::rest_motion_rest(40, 2, 2);
  for (const auto& v : all_variants()) {
    const auto s = make_detector(v.name, v.params)->score(sig.series);
    ASSERT_EQ(s.size(), sig.series.size()) << v.label();
    for (double x : s) ASSERT_TRUE(std::isfinite(x)) << v.label();
  }
}

TEST(Behaviour, ShortSignalIsOneWindow) {
  const auto sig = test::rest_motion_rest(40, 0.1, 0.05);  // 10 samples, shorter than most windows
  for (const auto& v : all_variants()) {
    const auto& params = find_algorithm(v.name)->params;
    if (std::none_of(params.begin(), params.end(), [](const ParamSpec& p) { return p.name == "window"; })) continue;  // no window
    const auto s = make_detector(v.name, v.params)->score(sig.series);
    ASSERT_EQ(s.size(), sig.series.size()) << v.label();
  }
}

}  // namespace
}  // namespace imubench
