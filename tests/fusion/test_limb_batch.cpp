// The 1-D filters' batch path (LimbFilter::run_limb over precomputed LimbInputs, which run() uses)
// must give the numbers of the sample-by-sample path through update(), bitwise: the study caches the
// inputs across tuner evaluations, so any difference would change published tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "algorithms/fusion/limb_common.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {

// Parameter variants that exercise every branch of the recursions that differs between families,
// chosen by the parameters a filter has.
std::vector<ParamSet> variants(const AlgorithmInfo& a) {
  auto has = [&](const char* name) {
    return std::any_of(a.params.begin(), a.params.end(), [&](const ParamSpec& p) { return p.name == name; });
  };
  auto has_choice = [&](const char* name, const char* value) {
    for (const auto& p : a.params)
      if (p.name == name) return std::find(p.choices.begin(), p.choices.end(), value) != p.choices.end();
    return false;
  };
  std::vector<ParamSet> v{{}, {{"convention", std::string("rig")}}};
  if (has("variance")) v.push_back({{"variance", std::string("causal")}, {"causal_s", 1.5}});
  if (has("joseph")) v.push_back({{"init", std::string("zero")}, {"joseph", true}});
  if (has_choice("form", "absolute")) v.push_back({{"form", std::string("absolute")}});
  if (has_choice("switch", "RQ")) v.push_back({{"switch", std::string("RQ")}, {"beta2", 3.0}, {"alpha2", 500.0}});
  if (has("offset_deg")) v.push_back({{"offset_deg", 300.0}});
  if (has("offset_deg") && has("L")) v.push_back({{"offset_deg", 300.0}, {"L", 4}});
  if (has("detrend")) v.push_back({{"detrend", std::string("line")}, {"L", 2}});
  return v;
}

ImuSeries test_signal() {
  SignalOptions o;
  o.duration_s = 20.0;
  o.gyr_noise_rad_s = 0.01;
  o.acc_noise_m_s2 = 0.2;
  o.mag_noise_ut = 0.5;
  o.gyr_bias_rad_s = Vec3(0.0, 0.01, 0.0);
  o.seed = 3;
  return make_pitch_series(0.7, 0.4, 0.2, o);
}

}  // namespace

TEST(LimbBatch, RunEqualsStreamingBitwiseForEvery1DFilter) {
  const ImuSeries s = test_signal();
  std::size_t batched = 0;
  for (const AlgorithmInfo* info : algorithms_of(AlgorithmKind::limb_angle_filter)) {
    const AlgorithmInfo& a = *info;
    const std::vector<ParamSet> vs = variants(a);
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const ParamSet& ps = vs[i];
      SCOPED_TRACE(a.name + " variant " + std::to_string(i));
      const FilterOutput ref = make_filter(a.name, ps)->run_streaming(s, true);
      auto f = make_filter(a.name, ps);
      const FilterOutput out = f->run(s, true);
      ASSERT_EQ(out.angle_rad.size(), s.size());
      ASSERT_EQ(out.q_eb.size(), s.size());
      for (std::size_t k = 0; k < s.size(); ++k) {
        ASSERT_EQ(out.angle_rad[k], ref.angle_rad[k]) << "sample " << k;
        ASSERT_EQ(out.q_eb[k].coeffs(), ref.q_eb[k].coeffs()) << "sample " << k;
      }
      auto* lf = dynamic_cast<LimbFilter*>(f.get());
      ASSERT_NE(lf, nullptr);
      if (!lf->takes_limb_inputs()) continue;
      // Shared inputs, reused for a second run of the same object (the study's cache): same numbers.
      const LimbInputs in = lf->make_inputs(s);
      for (int rep = 0; rep < 2; ++rep) {
        const FilterOutput b = lf->run_limb(s, in, false);
        EXPECT_TRUE(b.q_eb.empty());
        ASSERT_EQ(b.angle_rad, ref.angle_rad);
      }
      ++batched;
    }
  }
  EXPECT_GE(batched, 16u * 3u);  // kf, kf_dynamic, kf_quest*, the 12 adaptive filters, several variants each
}

TEST(LimbBatch, InputsMatchStreamingDefinitions) {
  const ImuSeries s = test_signal();
  for (const LimbConvention c : {LimbConvention::pitch, LimbConvention::rig}) {
    const LimbInputs in = make_limb_inputs(s, c);
    ASSERT_EQ(in.size(), s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      ASSERT_EQ(in.z_deg[k], limb_projection_deg(s.acc_b[k], c));
      ASSERT_EQ(in.w_dps[k], limb_rate_dps(s.gyr_b[k], c));
      ASSERT_EQ(in.dt_s[k], s.dt(k));
    }
    const LimbVariances v = limb_record_variances(s, c);
    EXPECT_EQ(in.record.var_z, v.var_z);
    EXPECT_EQ(in.record.var_w, v.var_w);
  }
}

TEST(LimbBatch, RunLimbRefusesInputsOfAnotherConvention) {
  const ImuSeries s = test_signal();
  auto f = make_filter("kf");
  auto* lf = dynamic_cast<LimbFilter*>(f.get());
  ASSERT_NE(lf, nullptr);
  EXPECT_THROW(lf->run_limb(s, make_limb_inputs(s, LimbConvention::rig), false), std::invalid_argument);
}
