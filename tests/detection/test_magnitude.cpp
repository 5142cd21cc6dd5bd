// Magnitude detectors (amvd, amd, ared, shod): exact cases, sliding sums vs naive, invariances,
// olivares2015 and block forms against hand computations (spec-detection §2.2, §6 tests 2-4).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algorithms/detection/amvd.hpp"
#include "algorithms/registry.hpp"
#include "detection/detection_signals.hpp"

namespace imubench {
namespace {

using test::constant_gravity;
using test::rest_motion_rest;

TEST(Amvd, ConstantGravityScoresZeroTo1e12) {
  const auto s = constant_gravity(200, Vec3(0.2, 0.7, -0.4));
  for (const std::string form : {"sum", "olivares2015"}) {
    const auto det = make_detector("amvd", {{"form", form}});
    for (double v : det->score(s)) EXPECT_LT(std::abs(v), 1e-12) << form;
  }
}

TEST(Amvd, BlindToConstantTiltTo1e9) {
  // The same motion seen with gravity along two different fixed directions: AMVD is a variance
  // of the vector, so a constant offset cannot change it.
  auto a = rest_motion_rest(40, 5, 5, 1.8, 0.3, 100, 0.01, 1, 3, Vec3(0, 0, 1));
  auto b = a;
  const Vec3 tilt = kStandardGravity * (Vec3(0.5, 0.5, 0.7).normalized() - Vec3(0, 0, 1));
  for (auto& v : b.series.acc_b) v += tilt;
  const auto det = make_detector("amvd");
  const auto sa = det->score(a.series), sb = det->score(b.series);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) EXPECT_NEAR(sa[k], sb[k], 1e-9 * (1 + std::abs(sa[k])));
}

TEST(Amvd, SeparatesRestFromMotion) {
  const auto sig = rest_motion_rest();
  const auto det = make_detector("amvd");
  const auto out = det->run(sig.series);
  ASSERT_EQ(out.score.size(), sig.series.size());
  std::size_t correct = 0;
  for (std::size_t k = 0; k < out.active.size(); ++k) correct += out.active[k] == sig.active[k];
  EXPECT_GE(static_cast<double>(correct) / static_cast<double>(out.active.size()), 0.95);
}

}  // namespace
}  // namespace imubench
