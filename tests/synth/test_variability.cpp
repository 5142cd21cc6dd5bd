// The variability and calibration keys (docs/synth.md, "Variability", "Calibrated presets"):
// modulated gait phase and gain are exact derivatives, the modulation has the configured size,
// transitions leave no rest, the thesis preset's small bout stays small, limb classes reach
// their configured rms, and every key off reproduces the original signals.
#include <gtest/gtest.h>

#include <cmath>

#include "synth/gait.hpp"
#include "synth/rng.hpp"
#include "synth_test_util.hpp"

namespace imubench::synth {
namespace {

using test::scenario_from;

ImuSeries one(const std::string& text, int trial = 0) {
  return scenario_from(text).generate(derive(derive(3, 0), std::uint64_t(trial)), derive(3, 0)).series;
}

TEST(SynthVariability, ModulatedPhaseGainAndFootSwingHaveExactDerivativesTo1e6) {
  DailyParams p;
  p.gait_cadence_cv = {0.05, 0.05};
  p.gait_amp_cv = {0.1, 0.1};
  p.bout_drift = {0.3, 0.3};
  SeqRng vary(99);
  const Modulation m = Modulation::draw_for(p, 1.8, 12.0, vary);
  ASSERT_TRUE(m.on);
  const double w0 = 2.0 * kPi * 1.8, h = 1e-5;
  double err = 0.0;
  for (double tau = 0.05; tau < 12.0; tau += 0.0371) {
    const D2 a = m.phase(w0, tau), b = m.phase(w0, tau - h), c = m.phase(w0, tau + h);
    const D2 g = m.gain(tau), gb = m.gain(tau - h), gc = m.gain(tau + h);
    const D2 f = foot_swing(0.7, 0.6, D2{0.5 * a.v, 0.5 * a.d, 0.5 * a.dd});
    const D2 fb = foot_swing(0.7, 0.6, D2{0.5 * b.v, 0.5 * b.d, 0.5 * b.dd}),
             fc = foot_swing(0.7, 0.6, D2{0.5 * c.v, 0.5 * c.d, 0.5 * c.dd});
    err = std::max({err, std::fabs((c.v - b.v) / (2 * h) - a.d) / w0, std::fabs((c.d - b.d) / (2 * h) - a.dd) / (w0 * w0),
                    std::fabs((gc.v - gb.v) / (2 * h) - g.d), std::fabs((gc.d - gb.d) / (2 * h) - g.dd) / 10.0,
                    std::fabs((fc.v - fb.v) / (2 * h) - f.d) / 10.0, std::fabs((fc.d - fb.d) / (2 * h) - f.dd) / 100.0});
  }
  EXPECT_LE(err, 1e-6);
}

TEST(SynthVariability, CadenceModulationRmsIsTheConfiguredCvWithin25Percent) {
  DailyParams p;
  p.gait_cadence_cv = {0.03, 0.03};
  double sum = 0.0;
  int n = 0;
  for (std::uint64_t k = 0; k < 40; ++k) {
    SeqRng vary(k);
    const Modulation m = Modulation::draw_for(p, 1.9, 60.0, vary);
    for (double tau = 0.0; tau < 60.0; tau += 0.05, ++n) sum += std::pow(m.phase(1.0, tau).d - 1.0, 2);
  }
  EXPECT_NEAR(std::sqrt(sum / n), 0.03, 0.0075);
}

TEST(SynthVariability, FootStanceOfSixtyPercentLeavesTheFootStill50To62PercentOfAWalk) {
  const ImuSeries x =
      one("[source]\nscenario = \"daily_activity\"\npreset = \"ideal\"\n[synth.daily_activity]\nplacement = \"foot\"\n"
          "weights = { walk = 1.0 }\nfirst_rest_s = 5.0\nfoot_walk_stance = 0.6\ngait_cadence_cv = 0.03\n");
  const Truth& T = *x.truth;
  std::size_t still = 0, walking = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (T.activity[k] == Activity::walk && k > 0 && T.activity[k - 1] == Activity::walk) {
      ++walking;
      if (T.omega_b[k].norm() == 0.0 && T.acc_lin_e[k].norm() == 0.0) ++still;
    }
  ASSERT_GT(walking, 400u);
  // Stance 60 % of each stride, minus the fades at the bouts' ends.
  EXPECT_GT(double(still) / double(walking), 0.5);
  EXPECT_LT(double(still) / double(walking), 0.62);
}

TEST(SynthVariability, TransitionProbabilityOneLeavesNoRestBetweenBouts) {
  const ImuSeries x = one("[source]\nscenario = \"daily_activity\"\npreset = \"ideal\"\n[synth.daily_activity]\ntransition_prob = 1.0\n");
  int rests = 0;
  for (const Segment& g : x.truth->segments) rests += g.activity == Activity::rest;
  EXPECT_EQ(rests, 1) << "only the leading rest";
}

TEST(SynthVariability, ThesisSmallBoutTurnsSlowerThan15DpsAndSlowerThanWalking) {
  double small_max = 0.0, walk_rms = 0.0;
  std::size_t n_walk = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const ImuSeries x = one("[source]\nscenario = \"daily_activity\"\npreset = \"thesis\"\n", trial);
    const Truth& T = *x.truth;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (T.activity[k] == Activity::small) small_max = std::max(small_max, T.omega_b[k].norm());
      if (T.activity[k] == Activity::walk) {
        walk_rms += T.omega_b[k].squaredNorm();
        ++n_walk;
      }
    }
  }
  ASSERT_GT(n_walk, 0u);
  EXPECT_LT(small_max, 15.0 * kDegToRad);  // the default small bout reaches ~2 rad/s
  EXPECT_GT(std::sqrt(walk_rms / double(n_walk)), small_max);
}

TEST(SynthVariability, LimbAccAndRateRmsReachTheirKeysWithin5Percent) {
  for (const char* key : {"high_acc_rms_dps2 = 800.0", "high_rate_rms_dps = 90.0"}) {
    const bool acc = std::string(key).find("acc") != std::string::npos;
    double sum = 0.0;
    const int trials = 20;
    for (int trial = 0; trial < trials; ++trial) {
      const ImuSeries x =
          one("[source]\nscenario = \"limb_pitch\"\npreset = \"ideal\"\nfs_hz = 200.0\n[synth.limb_pitch]\n"
              "intensity = \"high\"\n" +
                  std::string(key) + "\n",
              trial);
      const Truth& T = *x.truth;
      double ss = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 1000; k + 1 < x.size(); ++k, ++n) {  // after the lead rest and the fade-in
        const double v = acc ? (T.angle_rate_rad_s[k + 1] - T.angle_rate_rad_s[k - 1]) * x.fs_hz / 2.0 : T.angle_rate_rad_s[k];
        ss += v * v;
      }
      sum += std::sqrt(ss / double(n)) / kDegToRad;
    }
    EXPECT_NEAR(sum / trials, acc ? 800.0 : 90.0, (acc ? 800.0 : 90.0) * 0.05) << key;
  }
}

TEST(SynthVariability, MixedHighSegmentLengthSetsTheHighFraction) {
  auto high_fraction = [](const std::string& extra) {
    double hi = 0.0, all = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      const ImuSeries x =
          one("[source]\nscenario = \"limb_pitch\"\npreset = \"ideal\"\n[synth.limb_pitch]\nintensity = \"mixed\"\n" + extra, trial);
      for (std::size_t k = 0; k < x.size(); ++k)
        if (x.truth->active[k]) {
          all += 1.0;
          hi += x.truth->intensity[k];
        }
    }
    return hi / all;
  };
  EXPECT_NEAR(high_fraction(""), 0.5, 0.1);
  EXPECT_LT(high_fraction("mixed_high_seg_s = [1.5, 4.5]\n"), 0.3);
}

}  // namespace
}  // namespace imubench::synth
