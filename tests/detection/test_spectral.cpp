// Spectral detectors fsd / ltsd (docs/studies/detection.md#spectral-detectors-fsd-and-ltsd,
// #tests).
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/detection/spectral_common.hpp"
#include "algorithms/registry.hpp"
#include "detection/detection_signals.hpp"

namespace imubench {
namespace {

TEST(Spectral, ConstantInputIsZeroDbEveryFrameTo1e5) {
  const auto s = test::constant_gravity(400, Vec3(0.1, 0.2, 0.9));
  for (const std::string name : {"fsd", "ltsd"})
    for (const std::string input : {"acc", "sum"})
      for (const std::string env : {"causal", "symmetric"}) {
        ParamSet p{{"input", input}};
        if (name == "ltsd") p["envelope"] = env;
        for (double v : make_detector(name, p)->score(s)) ASSERT_NEAR(v, 0.0, 1e-5) << name << " " << input;
      }
}

TEST(Spectral, CausalLtsdOfOrderZeroEqualsFsdTo1e12) {
  const auto sig = test::rest_motion_rest();
  for (const std::string upd : {"gated", "frozen"}) {
    const ParamSet p{{"window", std::int64_t{12}}, {"hop", std::int64_t{5}}, {"threshold", 4.0}, {"noise_update", upd}};
    ParamSet q = p;
    q["order"] = std::int64_t{0};
    const auto a = make_detector("fsd", p)->score(sig.series);
    const auto b = make_detector("ltsd", q)->score(sig.series);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_NEAR(a[k], b[k], 1e-12) << upd << " " << k;
  }
}

TEST(Spectral, SweepEqualsPerThresholdRun) {
  const auto sig = test::rest_motion_rest();
  const std::vector<double> th{0, 2, 4, 8, 16, 28};
  for (const std::string name : {"fsd", "ltsd"}) {
    const auto det = make_detector(name);
    ASSERT_TRUE(det->threshold_dependent());
    const auto counts = det->sweep(sig.series, sig.active, th);
    for (std::size_t i = 0; i < th.size(); ++i) {
      const auto d = make_detector(name, {{"threshold", th[i]}});
      const auto out = d->run(sig.series);
      Confusion c;
      for (std::size_t k = 0; k < out.active.size(); ++k) {
        if (sig.active[k]) (out.active[k] ? c.tp : c.fn)++;
        else (out.active[k] ? c.fp : c.tn)++;
      }
      EXPECT_EQ(counts[i].tp, c.tp) << name << " th " << th[i];
      EXPECT_EQ(counts[i].fp, c.fp) << name << " th " << th[i];
      EXPECT_EQ(counts[i].tn, c.tn) << name << " th " << th[i];
      EXPECT_EQ(counts[i].fn, c.fn) << name << " th " << th[i];
    }
  }
}

// The authors' single initial noise frame (docs/studies/detection.md#spectral-detectors-fsd-and-ltsd):
// on |a| the clean signal's result depends on its noise draw, on five frames far less. AUC over the
// behavioural test's thresholds, 12 noise draws of rest_motion_rest.
TEST(Spectral, OneInitialFrameOnAccFailsOnSomeNoiseDrawsFiveDoNot) {
  std::vector<double> th;
  for (double t = 0; t <= 28; t += 0.5) th.push_back(t);
  for (const std::int64_t init : {1, 5}) {
    int below = 0;
    double worst = 1.0;
    for (unsigned seed = 1; seed <= 12; ++seed) {
      const auto sig = test::rest_motion_rest(40.0, 10.0, 10.0, 1.8, 0.3, 100.0, 0.01, 1.0, seed);
      const auto det = make_detector("ltsd", {{"input", std::string("acc")}, {"init_frames", init}});
      const double auc = auc_trapezoid(det->prepare(sig.series)->sweep(sig.active, th));
      below += auc < 0.9 ? 1 : 0;
      worst = std::min(worst, auc);
    }
    if (init == 1)
      EXPECT_GE(below, 3) << "worst AUC " << worst;  // measured: 6 of 12 below 0.9, the worst 0.43
    else
      EXPECT_EQ(below, 0) << "worst AUC " << worst;  // measured: the worst 0.91
  }
}

TEST(Spectral, AuthorsAlignmentLeavesTailUnscored) {
  // L = 50, W = 20, H = 19: frames at 0 and 19 cover samples 0..38; 39..49 score 0.
  const auto sig = test::rest_motion_rest(40, 0.5, 0.25);
  ASSERT_EQ(sig.series.size(), 50u);
  detection::SpectralConfig c;
  c.align = detection::Align::authors;
  std::vector<double> x(50);
  for (std::size_t k = 0; k < 50; ++k) x[k] = 1.0 + 0.1 * std::sin(0.7 * static_cast<double>(k));
  detection::SpectralFrames f(x, c);
  ASSERT_EQ(f.frames(), 2u);
  for (std::size_t n = 0; n < 50; ++n) EXPECT_EQ(f.sample_frame()[n], n < 19 ? 0 : (n < 39 ? 1 : -1)) << n;
  detection::SpectralConfig cc;
  detection::SpectralFrames g(x, cc);
  // centre: centres at 9.5 and 28.5; sample 19 is equidistant -> earlier frame.
  for (std::size_t n = 0; n < 50; ++n) EXPECT_EQ(g.sample_frame()[n], n <= 19 ? 0 : 1) << n;
}

}  // namespace
}  // namespace imubench
