#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/fusion/kf.hpp"
#include "algorithms/fusion/kf_dynamic.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
#include "fusion/internals_check.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
double rmse_deg_after(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  double acc = 0.0;
  std::size_t n = 0;
  for (std::size_t k = n0; k < s.size(); ++k, ++n) {
    const double e = rad2deg(out.angle_rad[k] - s.truth->angle_rad[k]);
    acc += e * e;
  }
  return std::sqrt(acc / static_cast<double>(n));
}
}  // namespace

TEST(Kf, StaticAngleWithBiasConvergesWithin0p5Deg) {
  ASSERT_EQ(find_algorithm("kf")->descriptor.kind, AlgorithmKind::limb_angle_filter);
  SignalOptions o;
  o.fs_hz = 40.0;
  o.acc_noise_m_s2 = 0.05;
  o.gyr_noise_rad_s = deg2rad(0.5);
  o.gyr_bias_rad_s = Vec3(0, deg2rad(0.5), 0);
  const ImuSeries s = make_static_series(0.0, deg2rad(30.0), 0.0, o);
  for (const char* form : {"scaled", "absolute"}) {
    auto f = make_filter("kf", {{"form", std::string(form)}});
    const FilterOutput out = f->run(s);
    EXPECT_LT(rmse_deg_after(out, s, 800), 0.5) << form;
    EXPECT_NEAR(dynamic_cast<const Kf&>(*f).internals().bias_dps, 0.5, 0.2) << form << ": bias estimate (deg/s)";
  }
}

TEST(Kf, TracksSlowPitchBetterThanAccelerometerAloneWithin1Deg) {
  SignalOptions o;
  o.fs_hz = 40.0;
  o.acc_noise_m_s2 = 0.3;
  o.gyr_noise_rad_s = deg2rad(0.3);
  const ImuSeries s = make_pitch_series(deg2rad(40.0), 0.2, deg2rad(10.0), o);
  auto f = make_filter("kf", {{"alpha", 10.0}});
  const FilterOutput out = f->run(s);
  auto p = make_filter("kf", {{"alpha", 1e-9}});  // R → 0: the output follows the accelerometer
  const FilterOutput acc_only = p->run(s);
  const double r = rmse_deg_after(out, s, 300);
  EXPECT_LT(r, 1.0);
  EXPECT_LT(r, rmse_deg_after(acc_only, s, 300));
}

TEST(Kf, RigConventionIsNinetyMinusPitchTo1e9) {
  SignalOptions o;
  o.fs_hz = 40.0;
  o.duration_s = 5.0;
  const ImuSeries s = make_static_series(0.0, deg2rad(25.0), 0.0, o);
  auto f = make_filter("kf", {{"convention", std::string("rig")}});
  const FilterOutput out = f->run(s);
  EXPECT_NEAR(rad2deg(out.angle_rad.back()), 65.0, 1e-9);
}

// The kf family's typed internals are what diagnostics() lists, and they hold the filter's state:
// a gain in (0, 1), a positive angle variance, and (kf_dynamic) every sample marked.
TEST(Kf, TypedInternalsAgreeWithTheNameValueView) {
  SignalOptions o;
  o.fs_hz = 40.0;
  o.duration_s = 20.0;
  o.acc_noise_m_s2 = 0.3;
  o.gyr_noise_rad_s = deg2rad(0.3);
  const ImuSeries s = make_pitch_series(deg2rad(40.0), 0.5, deg2rad(10.0), o);
  auto kf = make_filter("kf");
  kf->run(s);
  const Kf::Internals k = dynamic_cast<const Kf&>(*kf).internals();
  EXPECT_GT(k.gain, 0.0);
  EXPECT_LT(k.gain, 1.0);
  EXPECT_GT(k.p_angle, 0.0);
  expect_diagnostics(*kf, {{"gain", k.gain}, {"bias_dps", k.bias_dps}, {"p_angle", k.p_angle}});

  auto dyn = make_filter("kf_dynamic");
  dyn->run(s);
  const KfDynamic::Internals d = dynamic_cast<const KfDynamic&>(*dyn).internals();
  EXPECT_EQ(d.marker.marker_missing, 0u);
  EXPECT_GE(d.marker.intense_fraction, 0.0);
  EXPECT_LE(d.marker.intense_fraction, 1.0);
  expect_diagnostics(*dyn, {{"gain", d.gain},
                            {"bias_dps", d.bias_dps},
                            {"p_angle", d.p_angle},
                            {"marker", d.marker.marker},
                            {"intense_fraction", d.marker.intense_fraction},
                            {"marker_missing", static_cast<double>(d.marker.marker_missing)}});
  dyn->reset(s.fs_hz, nullptr);  // no sample since: no marker
  EXPECT_EQ(dynamic_cast<const KfDynamic&>(*dyn).internals().marker.marker, 0);
}

// The engine shares precomputed inputs by key text: the choices, held as enums, still spell their
// texts there (the marker's detector settings, the convention, QUEST's mode and form).
TEST(Kf, SharedInputKeysSpellTheChoiceTexts) {
  auto f = make_filter("kf_quest_dynamic", {{"convention", std::string("rig")}, {"mode", std::string("6d")}});
  const std::vector<SharedInput> in = f->shared_inputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].key, "marker|fsd align=authors threshold=6");
  EXPECT_EQ(in[1].key, "limb|rig|quest mode=6d form=davenport a1=0.3 a2=0.9 dip_deg=nan dip_window_s=1");
  EXPECT_EQ(make_filter("kf_dynamic", {{"align", std::string("centre")}})->shared_inputs().front().key,
            "marker|fsd align=centre threshold=6");
}
