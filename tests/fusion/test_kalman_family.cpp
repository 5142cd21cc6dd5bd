// The Kalman family beyond kf (docs/studies/orientation.md#gated-fusion-inmed-2014,
// #quaternion-ekf): kf_dynamic against kf on mixed smooth/intense synthetic motion, kf_quest, and
// the quaternion EKFs (Jacobian, static convergence, slow rotation).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "algorithms/core/orientation_metrics.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/ekf.hpp"
#include "algorithms/fusion/ekf_common.hpp"
#include "algorithms/fusion/ekf_gated_common.hpp"
#include "algorithms/fusion/ekf_quest.hpp"
#include "algorithms/fusion/kf_dynamic.hpp"
#include "algorithms/fusion/ukf.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
#include "fusion/internals_check.hpp"
#include "synth/synth.hpp"
#include "tests/support/random_draws.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {

std::vector<ImuSeries> mixed_limb_signals(int n) {
  const toml::table t = toml::parse(
      std::string_view("[source]\nkind = \"synth\"\nscenario = \"limb_pitch\"\n[synth.limb_pitch]\nintensity = \"mixed\"\n"),
      std::string_view("test.toml"));
  const auto sc = synth::Scenario::from_toml(*t["source"].as_table(), t["synth"].as_table(), "test.toml");
  std::vector<ImuSeries> v;
  for (int k = 1; k <= n; ++k) v.push_back(sc.generate(500 + k, 99).series);
  return v;
}

double rmse_from(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  return angle_rmse_deg(out.angle_rad, s.truth->angle_rad, n0);
}

double incl_rms_deg(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  double m = 0.0;
  for (std::size_t k = n0; k < s.size(); ++k)
    m += std::pow(rad2deg(attitude_error(out.q_eb[k], s.truth->q_eb[k]).inclination_rad), 2);
  return std::sqrt(m / static_cast<double>(s.size() - n0));
}
double total_rms_deg(const FilterOutput& out, const ImuSeries& s, std::size_t n0) {
  double m = 0.0;
  for (std::size_t k = n0; k < s.size(); ++k) m += std::pow(rad2deg(quat_angle_between(out.q_eb[k], s.truth->q_eb[k])), 2);
  return std::sqrt(m / static_cast<double>(s.size() - n0));
}

// Best RMSE over a log grid of one parameter (per-signal optimum, the thesis's protocol).
template <class F>
double best_over_grid(F&& rmse_at) {
  double best = INFINITY;
  for (double e = -2.0; e <= 6.0; e += 0.5) best = std::min(best, rmse_at(std::pow(10.0, e)));
  return best;
}

}  // namespace

TEST(KfDynamic, OracleMarkerBeatsKfOnMixedLimbPitchBy10Percent) {
  const auto sigs = mixed_limb_signals(4);
  double sum_kf = 0.0, sum_dyn = 0.0;
  for (const auto& s : sigs) {
    ASSERT_EQ(s.truth->intensity.size(), s.size());
    const std::size_t n0 = static_cast<std::size_t>(7.5 * s.fs_hz);
    const double kf = best_over_grid([&](double a) { return rmse_from(make_filter("kf", {{"alpha", a}})->run(s), s, n0); });
    // (α1, α2) on a coarse 2-D grid that contains α1 = α2, so kf_dynamic nests kf.
    double dyn = INFINITY;
    for (double e1 = -2.0; e1 <= 6.0; e1 += 1.0)
      for (double e2 = -2.0; e2 <= 6.0; e2 += 1.0) {
        const ParamSet ps{{"detector", std::string("oracle")}, {"alpha1", std::pow(10.0, e1)}, {"alpha2", std::pow(10.0, e2)}};
        dyn = std::min(dyn, rmse_from(make_filter("kf_dynamic", ps)->run(s), s, n0));
      }
    std::printf("[ kf_dynamic ] %s: kf best %.3f deg, kf_dynamic(oracle) best %.3f deg\n", s.source.c_str(), kf, dyn);
    EXPECT_LE(dyn, kf * 1.0001);
    sum_kf += kf, sum_dyn += dyn;
  }
  std::printf("[ kf_dynamic ] mean: kf %.3f, kf_dynamic %.3f deg\n", sum_kf / sigs.size(), sum_dyn / sigs.size());
  EXPECT_LT(sum_dyn, 0.9 * sum_kf);
}

TEST(KfDynamic, EqualSetsReproduceKfTo1e12) {
  const auto s = mixed_limb_signals(1).front();
  const auto kf = make_filter("kf", {{"alpha", 30.0}})->run(s);
  for (const char* det : {"oracle", "fsd"}) {
    const auto dyn = make_filter("kf_dynamic", {{"detector", std::string(det)}, {"alpha1", 30.0}, {"alpha2", 30.0}})->run(s);
    double m = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) m = std::max(m, std::abs(dyn.angle_rad[k] - kf.angle_rad[k]));
    EXPECT_LT(m, 1e-12) << det;
  }
}

TEST(KfDynamic, FsdMarkerDefaultMarksSomeIntenseAndOracleNeedsTruth) {
  const auto s = mixed_limb_signals(1).front();
  auto f = make_filter("kf_dynamic");
  f->run(s);
  const MarkerInternals marker = dynamic_cast<const KfDynamic&>(*f).internals().marker;
  const double frac = marker.intense_fraction;
  const std::size_t missing = marker.marker_missing;
  std::printf("[ kf_dynamic ] fsd (6 dB, authors) intense fraction %.3f\n", frac);
  EXPECT_GT(frac, 0.02);
  EXPECT_LT(frac, 0.98);
  EXPECT_EQ(missing, 0u);
  SignalOptions o;
  o.duration_s = 2.0;
  const ImuSeries plain = make_static_series(0.0, 0.3, 0.0, o);
  EXPECT_THROW(make_filter("kf_dynamic", {{"detector", std::string("oracle")}})->run(plain), std::invalid_argument);
  EXPECT_THROW(make_filter("kf_dynamic", {{"detector", std::string("nope")}}), ParamError);
}

TEST(KfQuest, SixDEqualsKfAndNineDTracksStaticPitchWithin0p5Deg) {
  SignalOptions o;
  o.fs_hz = 40.0;
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  o.gyr_noise_rad_s = deg2rad(0.3);
  const ImuSeries s = make_pitch_series(deg2rad(30.0), 0.1, deg2rad(10.0), o);
  const auto kf = make_filter("kf", {{"alpha", 20.0}})->run(s);
  const auto kq6 = make_filter("kf_quest", {{"alpha", 20.0}, {"mode", std::string("6d")}})->run(s);
  double m = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) m = std::max(m, std::abs(kq6.angle_rad[k] - kf.angle_rad[k]));
  EXPECT_LT(m, 1e-9);
  auto f9 = make_filter("kf_quest", {{"alpha", 20.0}});
  EXPECT_TRUE(f9->uses_mag());
  const double r9 = rmse_from(f9->run(s), s, 300);
  std::printf("[ kf_quest ] 9d RMSE %.3f deg\n", r9);
  EXPECT_LT(r9, 0.5);
  const double rd = rmse_from(make_filter("kf_quest_dynamic")->run(s), s, 300);
  std::printf("[ kf_quest_dynamic ] defaults RMSE %.3f deg\n", rd);
  EXPECT_LT(rd, 1.0);
}

TEST(Ekf, MeasurementJacobianMatchesCentralDifferencesTo1e6) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd;
  for (int t = 0; t < 20; ++t) {
    Eigen::Vector4d q = test::draw_quat(rng, nd).coeffs();
    q.normalize();
    const Vec3 v = test::draw_vec3(rng, nd).normalized();
    const auto J = ekf_rotate_t_jacobian(q, v);
    const Quat qq(q[0], q[1], q[2], q[3]);
    EXPECT_LT((ekf_rotate_t(q, v) - qq.conjugate() * v).norm(), 1e-12);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      Eigen::Vector4d qp = q, qm = q;
      qp[i] += h, qm[i] -= h;
      const Vec3 num = (ekf_rotate_t(qp, v) - ekf_rotate_t(qm, v)) / (2 * h);
      EXPECT_LT((num - J.col(i)).norm(), 1e-6 * std::max(1.0, num.norm())) << "column " << i;
    }
  }
}

TEST(Ekf, StaticConvergesFromWrongStartWithin0p5Deg) {
  SignalOptions o;
  o.fs_hz = 100.0;
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  o.gyr_noise_rad_s = deg2rad(0.2);
  const ImuSeries s = make_static_series(deg2rad(25.0), deg2rad(-35.0), deg2rad(60.0), o);
  for (const char* name : {"ekf", "ekf_quest", "ekf_gated", "ekf_quest_gated"}) {
    auto f = make_filter(name);
    // Start 40 deg away: the filter must pull itself to the acc/mag attitude.
    const Quat wrong = quat_from_euler_zyx(0.0, 0.0, 0.0);
    f->prepare(s);
    f->reset(s.fs_hz, &wrong);
    FilterOutput out;
    for (std::size_t k = 0; k < s.size(); ++k) {
      f->update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
      out.q_eb.push_back(f->q_eb());
    }
    const double tot = total_rms_deg(out, s, 2000);
    std::printf("[ %s ] static total RMS after 20 s %.3f deg (start error %.1f deg)\n", name, tot,
                rad2deg(quat_angle_between(wrong, s.truth->q_eb[0])));
    EXPECT_LT(tot, 0.5) << name;
  }
}

TEST(Ekf, TracksSlowRotationWithin0p5DegTotal) {
  SignalOptions o;
  o.fs_hz = 100.0;
  o.duration_s = 60.0;
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  o.gyr_noise_rad_s = deg2rad(0.2);
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), Vec3(0.3, -0.2, 0.25), o);
  for (const char* name : {"ekf", "ekf_quest", "ekf_gated", "ekf_quest_gated"}) {
    const auto out = make_filter(name)->run(s);
    const double tot = total_rms_deg(out, s, 1000), inc = incl_rms_deg(out, s, 1000);
    std::printf("[ %s ] slow rotation 9d total %.3f, inclination %.3f deg\n", name, tot, inc);
    EXPECT_LT(tot, 0.5) << name;
    const auto out6 = make_filter(name, {{"mode", std::string("6d")}})->run(s);
    const double inc6 = incl_rms_deg(out6, s, 1000);
    std::printf("[ %s ] slow rotation 6d inclination %.3f deg\n", name, inc6);
    EXPECT_LT(inc6, 0.5) << name << " 6d";
  }
}

// The EKF family's and ukf's typed internals are what diagnostics() lists, and the covariance trace
// shrinks from P0 = p0 I as the measurements come in (ekf: 4 p0, ukf: 3 p0).
TEST(Ekf, TypedInternalsAgreeWithTheNameValueView) {
  SignalOptions o;
  o.duration_s = 20.0;
  o.acc_noise_m_s2 = 0.05;
  o.mag_noise_ut = 0.3;
  o.gyr_noise_rad_s = deg2rad(0.2);
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.2, -0.3, 1.0), Vec3(0.3, -0.2, 0.25), o);
  auto ekf = make_filter("ekf"), quest = make_filter("ekf_quest"), ukf = make_filter("ukf");
  for (auto* f : {ekf.get(), quest.get(), ukf.get()}) f->run(s);
  const EkfInternals e = dynamic_cast<const Ekf&>(*ekf).internals(), q = dynamic_cast<const EkfQuest&>(*quest).internals(),
                     u = dynamic_cast<const Ukf&>(*ukf).internals();
  EXPECT_GT(e.p_trace, 0.0);
  EXPECT_LT(e.p_trace, 4 * 0.1);
  EXPECT_GT(q.p_trace, 0.0);
  EXPECT_LT(q.p_trace, 4 * 0.1);
  EXPECT_GT(u.p_trace, 0.0);
  EXPECT_LT(u.p_trace, 3 * 0.1);
  expect_diagnostics(*ekf, {{"p_trace", e.p_trace}});
  expect_diagnostics(*quest, {{"p_trace", q.p_trace}});
  expect_diagnostics(*ukf, {{"p_trace", u.p_trace}});
  for (const char* name : {"ekf_gated", "ekf_quest_gated"}) {
    auto f = make_filter(name);
    f->run(s);
    const EkfGatedBase::Internals g = dynamic_cast<const EkfGatedBase&>(*f).internals();
    EXPECT_GT(g.p_trace, 0.0) << name;
    EXPECT_LT(g.p_trace, 4 * 0.1) << name;
    EXPECT_EQ(g.marker.marker_missing, 0u) << name;
    expect_diagnostics(*f, {{"p_trace", g.p_trace},
                            {"marker", g.marker.marker},
                            {"intense_fraction", g.marker.intense_fraction},
                            {"marker_missing", static_cast<double>(g.marker.marker_missing)}});
  }
}
