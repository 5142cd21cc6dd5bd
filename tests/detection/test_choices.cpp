// The detectors' choices are enums bound to their texts (algorithms/detection/detector_choices.hpp
// and each detector's table): every text of every choice parameter of every registered detector
// selects its own value. A text mapped to the wrong enum value, or two texts to one, shows here as
// a default outside the texts or as two texts giving the same score.
#include <gtest/gtest.h>

#include <algorithm>

#include "algorithms/registry.hpp"
#include "detection/detection_signals.hpp"

namespace imubench {
namespace {

TEST(DetectorChoices, DefaultIsOneOfTheTexts) {
  for (const auto& a : algorithms()) {
    if (a.family != Family::detector) continue;
    for (const auto& p : a.params) {
      if (p.type != ParamType::choice) continue;
      const auto* d = std::get_if<std::string>(&p.default_value);
      ASSERT_NE(d, nullptr) << a.name << " " << p.name;
      EXPECT_NE(std::find(p.choices.begin(), p.choices.end(), *d), p.choices.end()) << a.name << " " << p.name << " = " << *d;
    }
  }
}

TEST(DetectorChoices, EveryTextGivesItsOwnScore) {
  const auto sig = test::rest_motion_rest(40.0, 4.0, 4.0);
  for (const auto& a : algorithms()) {
    if (a.family != Family::detector) continue;
    for (const auto& p : a.params) {
      if (p.type != ParamType::choice) continue;
      std::vector<std::vector<double>> scores;
      for (const auto& text : p.choices) {
        ParamSet ps = a.descriptor.tests.params;  // e.g. fsd/ltsd's noise estimate that does not stall at rest
        ps[p.name] = text;
        const auto score = make_detector(a.name, ps)->score(sig.series);
        for (std::size_t k = 0; k < scores.size(); ++k)
          EXPECT_NE(score, scores[k]) << a.name << " " << p.name << ": " << text << " scores as " << p.choices[k];
        scores.push_back(score);
      }
    }
  }
}

}  // namespace
}  // namespace imubench
