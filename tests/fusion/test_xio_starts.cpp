// The x-io-style filters' starts (madgwick, mahony: init = triad | broad_example | identity) and
// their NWU frame: each start equals the run reset to that attitude, bit for bit; the BROAD example
// code's start is the transpose of the first sample's TRIAD attitude taken in a south-east-up frame.
// Their typed internals: madgwick's step β, mahony's integral feedback (minus the gyro bias).
#include <gtest/gtest.h>

#include <random>

#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/madgwick.hpp"
#include "algorithms/fusion/mahony.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
#include "fusion/internals_check.hpp"
#include "tests/support/random_draws.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
ImuSeries signal() {
  SignalOptions o;
  o.duration_s = 5.0;
  o.gyr_noise_rad_s = 0.002, o.acc_noise_m_s2 = 0.05, o.mag_noise_ut = 0.3;
  return make_constant_rate_series(quat_from_euler_zyx(0.4, -0.3, 2.0), Vec3(0.2, -0.1, 0.3), o);
}

// The BROAD example code's matrix (quatFromAccMag): columns x = (a × −m) × a, y = a × x, z = a.
Mat3 example_matrix(const Vec3& a, const Vec3& m) {
  const Vec3 x = a.cross(-m).cross(a), y = a.cross(x);
  Mat3 r;
  r.col(0) = x.normalized(), r.col(1) = y.normalized(), r.col(2) = a.normalized();
  return r;
}

// The filter's run from `init` equals its run reset to `start` (ENU), sample by sample.
void expect_start(const std::string& filter, const std::string& init, const Quat& start, const ImuSeries& s) {
  for (const char* precision : {"double", "float32"}) {
    const ParamSet ps{{"init", init}, {"precision", std::string(precision)}};
    const FilterOutput a = make_filter(filter, ps)->run(s);
    auto f = make_filter(filter, {{"precision", std::string(precision)}});
    f->reset(s.fs_hz, &start);
    for (std::size_t k = 0; k < s.size(); ++k) {
      f->update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
      ASSERT_LT(quat_angle_between(a.q_eb[k], f->q_eb()), 1e-12) << filter << " " << init << " " << precision << " " << k;
    }
  }
}
}  // namespace

TEST(XioFrame, NwuToEnuEqualsTheQuaternionProductBitwise) {
  const Quat z90(std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Quat q = test::draw_quat(rng, n).normalized();
    EXPECT_EQ(nwu_to_enu(q).coeffs(), (z90 * q).coeffs());
    EXPECT_EQ(enu_to_nwu(q).coeffs(), (z90.conjugate() * q).coeffs());
  }
}

TEST(XioStarts, EachInitEqualsTheRunResetToItsAttitude) {
  const ImuSeries s = signal();
  const Vec3 a = s.acc_b[0], m = s.mag_b[0];
  const Mat3 r = example_matrix(a, m);
  for (const char* filter : {"madgwick", "mahony"}) {
    expect_start(filter, "triad", quat_from_acc_mag(a, &m), s);
    expect_start(filter, "identity", nwu_to_enu(Quat::Identity()), s);
    expect_start(filter, "broad_example", nwu_to_enu(Quat(r)), s);
  }
}

// The example code's matrix, taken as body -> NWU, is (M R_eb)ᵀ with R_eb the first sample's TRIAD
// attitude (ENU) and M the change to south-east-up axes: a transpose of an attitude, not one.
TEST(XioStarts, BroadExampleStartIsTheTransposedTriadInSouthEastUpAxes) {
  const ImuSeries s = signal();
  const Vec3 a = s.acc_b[0], m = s.mag_b[0];
  const Mat3 r = example_matrix(a, m);
  Mat3 to_seu;
  to_seu << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Mat3 triad = quat_from_acc_mag(a, &m).toRotationMatrix();
  EXPECT_LT((r - (to_seu * triad).transpose()).cwiseAbs().maxCoeff(), 1e-12);
  // ... and that is far from the attitude itself (the truth here).
  EXPECT_GT(rad2deg(quat_angle_between(nwu_to_enu(Quat(r)), s.truth->q_eb[0])), 10.0);
}

// The typed internals are what diagnostics() lists; at rest mahony's integral term settles at minus
// the gyro bias (the corrected rate ω + I is then zero), in both precisions.
TEST(XioFilters, TypedInternalsAgreeWithTheNameValueView) {
  SignalOptions o;
  o.duration_s = 60.0;
  o.gyr_bias_rad_s = Vec3(deg2rad(0.5), deg2rad(0.5), deg2rad(-0.5));
  const ImuSeries s = make_static_series(0.3, -0.2, 1.0, o);
  for (const char* precision : {"double", "float32"}) {
    auto f = make_filter("mahony", {{"precision", std::string(precision)}});
    f->run(s);
    const Mahony::Internals in = dynamic_cast<const Mahony&>(*f).internals();
    EXPECT_LT(rad2deg((in.integral + o.gyr_bias_rad_s).cwiseAbs().maxCoeff()), 0.01) << precision;
    expect_diagnostics(*f, {{"bias_x", in.integral.x()}, {"bias_y", in.integral.y()}, {"bias_z", in.integral.z()}});
  }
  auto m = make_filter("madgwick", {{"beta", 0.2}});
  m->run(s);
  const Madgwick::Internals in = dynamic_cast<const Madgwick&>(*m).internals();
  EXPECT_EQ(in.beta, 0.2);
  expect_diagnostics(*m, {{"beta", in.beta}});
}
