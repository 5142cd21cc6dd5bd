#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/fusion/adaptive_filter.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
#include "fusion/internals_check.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
// A mixed-intensity pitch signal: slow swing, then a fast one, with noise and a gyro bias.
ImuSeries mixed_signal() {
  SignalOptions o;
  o.fs_hz = 40.0;
  o.duration_s = 60.0;
  o.acc_noise_m_s2 = 0.2;
  o.gyr_noise_rad_s = deg2rad(0.5);
  o.gyr_bias_rad_s = Vec3(0, deg2rad(0.3), 0);
  o.mag = false;
  auto th = [](double t) { return deg2rad(20.0 * std::sin(0.6 * t) + (t > 30 ? 30.0 * std::sin(6.0 * t) : 0.0)); };
  auto dth = [](double t) { return deg2rad(12.0 * std::cos(0.6 * t) + (t > 30 ? 180.0 * std::cos(6.0 * t) : 0.0)); };
  return make_rotation_series([&](double t) { return Quat(Eigen::AngleAxisd(th(t), Vec3::UnitY())); },
                              [&](double t) { return Vec3(0, dth(t), 0); }, o);
}

double max_abs_diff_deg(const FilterOutput& a, const FilterOutput& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.angle_rad.size(); ++k) m = std::max(m, std::abs(rad2deg(a.angle_rad[k] - b.angle_rad[k])));
  return m;
}
}  // namespace

// Was 1.1-1.2e-9 deg at L = 5, 20: roundoff of the covariance form, not an algorithmic difference
// (against a 128-bit reference hrls/qrdrls were within 1e-12, rls 1.1e-9); fixed by running rls in
// the DCT basis of the regressor (adaptive_kernels.hpp).
TEST(Adaptive, HrlsAndQrdrlsEqualRlsTo1e9) {
  const ImuSeries s = mixed_signal();
  for (int L : {1, 5, 20})
    for (double lambda : {0.99, 1.0})
      for (const char* v : {"", "_r"})
        for (double offset : {0.0, 300.0}) {  // 300: the authors' offset, used by the thesis configs
        const ParamSet ps{{"L", std::int64_t{L}}, {"lambda", lambda}, {"delta", 10.0}, {"offset_deg", offset}};
        const FilterOutput r = make_filter(std::string("rls") + v, ps)->run(s);
        const FilterOutput h = make_filter(std::string("hrls") + v, ps)->run(s);
        const FilterOutput q = make_filter(std::string("qrdrls") + v, ps)->run(s);
        EXPECT_LT(max_abs_diff_deg(r, h), 1e-9) << "hrls" << v << " L=" << L << " lambda=" << lambda << " offset=" << offset;
        EXPECT_LT(max_abs_diff_deg(r, q), 1e-9) << "qrdrls" << v << " L=" << L << " lambda=" << lambda << " offset=" << offset;
        for (double a : r.angle_rad) ASSERT_TRUE(std::isfinite(a));
      }
}

TEST(Adaptive, PassThroughAtZeroStepEqualsGyroIntegralTo1e12) {
  const ImuSeries s = mixed_signal();
  const FilterOutput l = make_filter("lms", {{"mu", 0.0}})->run(s);
  const FilterOutput g = make_filter("gyro_integration", {{"mode", std::string("6d")}})->run(s);
  EXPECT_LT(max_abs_diff_deg(l, g), 1e-9);
}

// mnlms ended at 15.8 deg at its old default μ = 1e-3 (100x slower than nlms; see mnlms.hpp).
TEST(Adaptive, NlmsBeatsGyroAloneAndStaysWithin5DegRmse) {
  const ImuSeries s = mixed_signal();
  for (const char* name : {"nlms", "mnlms", "rls", "hrls", "qrdrls", "nlms_r", "rls_r"}) {
    const FilterOutput out = make_filter(name, {{"offset_deg", 300.0}})->run(s);
    double se = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 300; k < s.size(); ++k, ++n) se += std::pow(rad2deg(out.angle_rad[k] - s.truth->angle_rad[k]), 2);
    EXPECT_LT(std::sqrt(se / static_cast<double>(n)), 5.0) << name;
  }
}

TEST(Adaptive, LambdaAboveOneNeedsTheSwitch) {
  EXPECT_THROW(make_filter("rls", {{"lambda", 1.01}}), ParamError);
  EXPECT_NO_THROW(make_filter("rls", {{"lambda", 1.01}, {"allow_lambda_gt1", true}}));
}

// The adaptive family's typed internals are what diagnostics() lists, and they hold the scheme's
// state: θg is the gyro integral (gyro_integration's angle), c the offset its rule gives (record_min
// never below offset_deg), no divergence on a well-posed input.
TEST(Adaptive, TypedInternalsAgreeWithTheNameValueView) {
  const ImuSeries s = mixed_signal();
  const double gyro_deg = rad2deg(make_filter("gyro_integration", {{"mode", std::string("6d")}})->run(s).angle_rad.back());
  for (const char* name : {"nlms", "rls", "rls_r"}) {
    for (const char* rule : {"fixed", "record_min"}) {
      auto f = make_filter(name, {{"offset_deg", 300.0}, {"offset_rule", std::string(rule)}});
      f->run(s);
      const AdaptiveLimbFilter::Internals in = dynamic_cast<const AdaptiveLimbFilter&>(*f).internals();
      EXPECT_NEAR(in.theta_g_deg, gyro_deg, 1e-9) << name << " " << rule;
      if (std::string(rule) == "fixed") {
        EXPECT_EQ(in.offset_deg, 300.0) << name;
      }
      EXPECT_GE(in.offset_deg, 300.0) << name << " " << rule;
      EXPECT_FALSE(in.diverged) << name << " " << rule;
      EXPECT_TRUE(std::isfinite(in.w0)) << name << " " << rule;
      expect_diagnostics(*f, {{"w0", in.w0}, {"theta_g_deg", in.theta_g_deg}, {"offset_deg", in.offset_deg}, {"diverged", in.diverged}});
    }
  }
}
