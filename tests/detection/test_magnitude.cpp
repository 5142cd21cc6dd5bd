// Magnitude detectors (amvd, amd, ared, shod): exact cases, sliding sums vs naive, invariances,
// olivares2015 and block forms against hand computations
// (docs/studies/detection.md#magnitude-detectors-amvd-amd-ared-and-shod, #tests).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algorithms/detection/amvd.hpp"
#include "algorithms/detection/magnitude_window.hpp"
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


// Samples in g along z (so the hand computations are 1-D): SI series for the detectors.
ImuSeries z_series(const std::vector<double>& az_g) {
  ImuSeries s;
  s.fs_hz = 40;
  for (std::size_t k = 0; k < az_g.size(); ++k) {
    s.t_s.push_back(static_cast<double>(k) / 40.0);
    s.acc_b.push_back(Vec3(0, 0, az_g[k] * kStandardGravity));
    s.gyr_b.push_back(Vec3::Zero());
  }
  return s;
}

void expect_scores(const std::vector<double>& got, const std::vector<double>& want, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << what << " sample " << k;
}

TEST(Magnitude, NoiselessGravityAllZeroTo1e12) {
  const auto s = constant_gravity(300, Vec3(-0.3, 0.1, 0.9));
  for (const std::string name : {"amvd", "amd", "ared", "shod"})
    for (const std::string form : {"sum", "olivares2015"})
      for (const std::string align : {"centre", "authors", "block"}) {
        const auto det = make_detector(name, {{"form", form}, {"align", align}});
        for (double v : det->score(s)) ASSERT_LT(std::abs(v), 1e-12) << name << " " << form << " " << align;
      }
}

TEST(Magnitude, Olivares2015MatchesHandComputedTo1e12) {
  // L = 4, W = 2 -> N = 3; windows start at 0 and 1; means 2 and 10/3 (g, along z).
  const auto s = z_series({1, 2, 3, 5});
  const ParamSet f{{"form", "olivares2015"}, {"window", std::int64_t{2}}, {"var_acc", 1.0}};
  const ParamSet fg{{"form", "olivares2015"}, {"window", std::int64_t{2}}};
  expect_scores(make_detector("amvd", f)->score(s), {1.0 / 3, 16.0 / 27, 1.0 / 27, 25.0 / 27}, "amvd");
  expect_scores(make_detector("amd", f)->score(s), {0.0, 1.0 / 3, 4.0 / 3, 16.0 / 3}, "amd");
  expect_scores(make_detector("shod", f)->score(s), {0.0, 1.0 / 3, 4.0 / 3, 16.0 / 3}, "shod");
  // ared: |w|^2 / N, unscaled; w along x in deg/s.
  auto g = s;
  const double w_dps[] = {1, 2, 0, 3};
  for (std::size_t k = 0; k < 4; ++k) g.gyr_b[k] = Vec3(deg2rad(w_dps[k]), 0, 0);
  expect_scores(make_detector("ared", fg)->score(g), {1.0 / 3, 4.0 / 3, 0.0, 3.0}, "ared");
}

TEST(Magnitude, SumFormAlignmentsMatchHandComputedTo1e12) {
  // W = 2 window values: s=0 [1,2] -> 0.25, s=1 [2,3] -> 0.25, s=2 [3,5] -> 1.
  const auto s = z_series({1, 2, 3, 5});
  const ParamSet base{{"window", std::int64_t{2}}};
  auto with = [&](const char* align) {
    ParamSet p = base;
    p["align"] = std::string(align);
    return make_detector("amvd", p)->score(s);
  };
  expect_scores(with("centre"), {0.25, 0.25, 0.25, 1.0}, "centre");
  expect_scores(with("authors"), {0.25, 0.25, 1.0, 1.0}, "authors");
  expect_scores(with("block"), {0.25, 0.25, 1.0, 1.0}, "block");
  // block: trailing L mod W samples score 0.
  const auto s5 = z_series({1, 2, 3, 5, 9});
  expect_scores(make_detector("amvd", {{"window", std::int64_t{2}}, {"align", "block"}})->score(s5),
                {0.25, 0.25, 1.0, 1.0, 0.0}, "block tail");
  // L < W: one window over the whole signal (mean 11/4, sum of squares 8.75 / 4).
  expect_scores(make_detector("amvd", {{"window", std::int64_t{10}}})->score(s), {8.75 / 4, 8.75 / 4, 8.75 / 4, 8.75 / 4},
                "short");
}

TEST(Magnitude, SlidingSumsEqualNaiveTo1e9OnEveryGridWindow) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  detection::DetectorSignals s;
  const std::size_t n = 100000;
  for (std::size_t k = 0; k < n; ++k) {
    s.acc.push_back(Vec3(0.2 * nd(rng), 0.2 * nd(rng), 1.0 + 0.2 * nd(rng)));  // offset 1 g
    s.gyr.push_back(Vec3(30 * nd(rng), 30 * nd(rng), 30 * nd(rng)));
  }
  std::vector<std::size_t> grid;
  for (std::size_t w = 2; w <= 30; ++w) grid.push_back(w);
  for (std::size_t w = 32; w <= 60; w += 4) grid.push_back(w);
  for (std::size_t w = 70; w <= 150; w += 10) grid.push_back(w);
  using K = detection::MagnitudeKind;
  for (K kind : {K::amvd, K::amd, K::ared, K::shod}) {
    for (std::size_t w : grid) {
      detection::MagnitudeConfig c;
      c.kind = kind;
      c.window = w;
      c.var_acc = 0.009;
      c.var_gyr = 5;
      c.gravity = 0.999;
      const auto v = detection::magnitude_window_values(s, c);
      ASSERT_EQ(v.size(), n - w + 1);
      // Running sums carry an absolute error of a few eps x the window sum between restarts, so
      // "relative" is taken against |naive| plus the signal's mean score (the score scale).
      double scale = 0;
      for (double x : v) scale += x;
      scale /= static_cast<double>(v.size());
      for (std::size_t st = 0; st < v.size(); st += 37) {
        Vec3 mean = Vec3::Zero();
        for (std::size_t k = st; k < st + w; ++k) mean += s.acc[k];
        mean /= static_cast<double>(w);
        double sum = 0;
        for (std::size_t k = st; k < st + w; ++k) {
          switch (kind) {
            case K::amvd: sum += (s.acc[k] - mean).squaredNorm() / c.var_acc; break;
            case K::amd: sum += std::pow(s.acc[k].norm() - c.gravity, 2) / c.var_acc; break;
            case K::ared: sum += s.gyr[k].squaredNorm() / c.var_gyr; break;
            case K::shod:
              sum += (s.acc[k] - c.gravity * mean.normalized()).squaredNorm() / c.var_acc +
                     s.gyr[k].squaredNorm() / c.var_gyr;
              break;
          }
        }
        const double naive = sum / static_cast<double>(w);
        ASSERT_NEAR(v[st], naive, 1e-9 * (std::abs(naive) + scale)) << "kind " << static_cast<int>(kind) << " W " << w << " s " << st;
      }
    }
  }
}

TEST(Magnitude, UnitsSiScalesAsExpectedTo1e9) {
  // amvd score in (m/s^2)^2 = g0^2 x the score in g^2 (var_acc = 1 both).
  const auto sig = rest_motion_rest(40, 3, 3);
  const auto g = make_detector("amvd")->score(sig.series);
  const auto si = make_detector("amvd", {{"units", "si"}})->score(sig.series);
  for (std::size_t k = 0; k < g.size(); ++k)
    EXPECT_NEAR(si[k], g[k] * kStandardGravity * kStandardGravity, 1e-9 * (1 + si[k]));
}

TEST(Magnitude, RejectsRawCounts) {
  auto sig = rest_motion_rest(40, 2, 2);
  sig.series.units.acc = TriadUnits::counts;
  EXPECT_THROW(make_detector("shod")->score(sig.series), std::invalid_argument);
}

}  // namespace
}  // namespace imubench
