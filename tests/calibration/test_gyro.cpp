// Gyroscope procedures of docs/studies/calibration.md#gyroscope-procedures on clean synthetic
// sessions built here.
#include <gtest/gtest.h>

#include "algorithms/calibration/coverage.hpp"
#include "algorithms/calibration/gyro_common.hpp"
#include "algorithms/calibration/static_detector.hpp"
#include "algorithms/registry.hpp"
#include "calibration/calib_test_util.hpp"
#include "tests/support/random_draws.hpp"

namespace imubench {
namespace {

// Static poses joined by constant-rate rotations about tilted axes; gyro y = A ω + b + b1 (T − 25),
// acc y = A_a f + b_a; the temperature rises linearly from 20 to 35 degC over the session.
struct Built {
  CalibSession s;
  SensorModel acc, gyr;
};

Built aided_session(int n_poses, const Vec3& b1 = Vec3::Zero()) {
  Built B;
  B.acc = test::random_model(21);
  B.gyr = test::random_model(22, 0.02, 0.5, 1.0, 0.02);
  CalibSession& s = B.s;
  s.kind = SensorKind::gyr;
  s.ref_norm = kStandardGravity;
  const double dt = 0.01;
  const std::size_t total = 300 + static_cast<std::size_t>(n_poses - 1) * 160;
  Mat3 R_eb = Mat3::Identity();
  const Vec3 g_e(0, 0, kStandardGravity);  // specific force at rest, up
  auto push = [&](const Vec3& w_b) {
    const double T = 20.0 + 15.0 * static_cast<double>(s.y.size()) / static_cast<double>(total);
    s.t_s.push_back(static_cast<double>(s.y.size()) * dt);
    s.temp_c.push_back(T);
    s.y.push_back(B.gyr.apply(w_b) + b1 * (T - 25.0));
    s.acc_y.push_back(B.acc.apply(R_eb.transpose() * g_e));
  };
  const auto axes = test::uniform_directions(static_cast<std::size_t>(n_poses), 31);
  for (int p = 0; p < n_poses; ++p) {
    StaticPose ps;
    ps.begin = s.y.size();
    for (int i = 0; i < (p == 0 ? 300 : 60); ++i) push(Vec3::Zero());
    ps.end = s.y.size();
    s.poses.push_back(ps);
    if (p + 1 == n_poses) break;
    // 1 s at 90 deg/s about a body axis; the last sample of the gap is at rest again.
    const Vec3 w = deg2rad(90.0) * axes[static_cast<std::size_t>(p)];
    for (int i = 0; i < 100; ++i) {
      push(w);
      R_eb = R_eb * Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix();
    }
  }
  for (auto& ps : s.poses) {
    Vec3 m = Vec3::Zero();
    for (std::size_t i = ps.begin; i < ps.end; ++i) m += s.y[i];
    ps.mean = m / static_cast<double>(ps.end - ps.begin);
  }
  return B;
}

/// Removes the samples [a, b) as a recording with missing samples would (times kept), shifting the poses after them.
void cut_samples(CalibSession& s, std::size_t a, std::size_t b) {
  auto cut = [&](auto& v) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(a), v.begin() + static_cast<std::ptrdiff_t>(b)); };
  cut(s.y);
  cut(s.t_s);
  cut(s.acc_y);
  cut(s.temp_c);
  for (auto& p : s.poses)
    if (p.begin >= b) {
      p.begin -= b - a;
      p.end -= b - a;
    }
}

TEST(GyroAccAided, RecoversGyroModelFromCleanSessionTo1e3) {
  Built B = aided_session(30);
  B.s.aiding = &B.acc;
  const CalibResult r = make_calibrator("gyro_acc_aided")->calibrate(B.s);
  ASSERT_FALSE(r.status.is_failed()) << r.status.code << " " << r.status.message;
  EXPECT_LT((r.model.A - B.gyr.A).norm() / B.gyr.A.norm(), 1e-9);
  EXPECT_LT((r.model.b - B.gyr.b).norm(), 1e-9);
  std::printf("gyro_acc_aided: rel A error %.3e\n", (r.model.A - B.gyr.A).norm() / B.gyr.A.norm());
}

TEST(GyroAccAided, WithoutAidingModelFailsWithBadInput) {
  Built B = aided_session(14);
  const CalibResult r = make_calibrator("gyro_acc_aided")->calibrate(B.s);
  EXPECT_TRUE(r.status.is_failed());
  EXPECT_EQ(r.status.code, "bad_input");
}

TEST(GyroAccAided, TemperatureVariantRecoversTheModelUnderARampTo1e9WhereTheRestBiasFails) {
  const Vec3 b1(2e-3, -1e-3, 1.5e-3);  // rad/s per degC: the rest's bias is off by up to 0.02 rad/s later
  Built B = aided_session(30, b1);
  B.s.aiding = &B.acc;
  const CalibResult rest = make_calibrator("gyro_acc_aided")->calibrate(B.s);
  ASSERT_FALSE(rest.status.is_failed()) << rest.status.message;
  EXPECT_GT((rest.model.A - B.gyr.A).norm() / B.gyr.A.norm(), 1e-3);
  const CalibResult temp = make_calibrator("gyro_acc_aided", {{"temp_order", std::int64_t{1}}})->calibrate(B.s);
  ASSERT_FALSE(temp.status.is_failed()) << temp.status.code << " " << temp.status.message;
  EXPECT_LT((temp.model.A - B.gyr.A).norm() / B.gyr.A.norm(), 1e-9);
  const auto tb = calib::TempBias::of(temp);
  ASSERT_TRUE(tb.has_value());
  EXPECT_LT((tb->b1 - b1).norm(), 1e-10);
  EXPECT_LT((tb->at(25.0) - B.gyr.b).norm(), 1e-9);
}

TEST(GyroAccAided, GapWithMissingSamplesIsNotIntegrated) {
  Built B = aided_session(30);
  B.s.aiding = &B.acc;
  // The 100 rotation samples between poses 5 and 6 are missing. Integrated across the 1 s time jump,
  // that gap would ask the refined bias to turn gravity by 90 deg.
  cut_samples(B.s, B.s.poses[5].end, B.s.poses[6].begin);
  const CalibResult r = make_calibrator("gyro_acc_aided", {{"refine_bias", true}})->calibrate(B.s);
  ASSERT_FALSE(r.status.is_failed()) << r.status.code << " " << r.status.message;
  EXPECT_LT((r.model.A - B.gyr.A).norm() / B.gyr.A.norm(), 1e-9);
  EXPECT_LT((r.model.b - B.gyr.b).norm(), 1e-9);
}

TEST(GyroCorrection, AppliesTheResultsTemperatureBiasOrItsConstantBias) {
  CalibResult r;
  r.model = SensorModel::from_affine((Mat3() << 1.02, 0.01, 0.0, 0.0, 0.98, 0.02, 0.01, 0.0, 1.01).finished(), Vec3(0.1, -0.2, 0.3));
  const Vec3 y(0.5, -0.4, 1.2);
  EXPECT_LT((calib::GyroCorrection(r).rate(y, 40.0) - r.model.invert(y)).norm(), 1e-15);
  calib::TempBias tb;
  tb.T0 = 30.0;
  tb.b0 = r.model.b;
  tb.b1 = Vec3(1e-3, 2e-3, -3e-3);
  tb.b2 = Vec3(1e-5, 0.0, 2e-5);
  r.extra.push_back({"temp_bias", tb.values()});
  const auto back = calib::TempBias::of(r);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->values(), tb.values());
  const Vec3 b40 = tb.b0 + 10.0 * tb.b1 + 100.0 * tb.b2;
  EXPECT_LT((calib::GyroCorrection(r).rate(y, 40.0) - r.model.A.inverse() * (y - b40)).norm(), 1e-14);
}

TEST(GyroKnownAngle, RecoversDiagonalScaleAndBiasTo1e9) {
  const Vec3 k(1.03, 0.97, 1.01), b(0.02, -0.01, 0.005);
  CalibSession s;
  s.kind = SensorKind::gyr;
  auto push = [&](const Vec3& w) {
    s.t_s.push_back(static_cast<double>(s.y.size()) * 0.01);
    s.y.push_back(k.asDiagonal() * w + b);
  };
  StaticPose p;
  for (int i = 0; i < 100; ++i) push(Vec3::Zero());
  p.end = s.y.size();
  s.poses.push_back(p);
  for (int t = 0; t < 6; ++t) {
    RotationSection r;
    r.begin = s.y.size();
    const double sign = t < 3 ? 1.0 : -1.0;
    const Vec3 w = sign * deg2rad(90.0) * Vec3::Unit(t % 3);
    for (int i = 0; i <= 400; ++i) push(w);
    r.end = s.y.size();
    r.told_rad = sign * deg2rad(360.0);
    r.axis_b = Vec3::Unit(t % 3);
    s.rotations.push_back(r);
  }
  const CalibResult r = make_calibrator("gyro_known_angle")->calibrate(s);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message;
  EXPECT_LT((r.model.A.diagonal() - k).norm(), 1e-9);
  EXPECT_LT((r.model.b - b).norm(), 1e-12);
}

TEST(GyroKnownAngle, TemperatureVariantRecoversTheScaleUnderARampTo1e9WhereThePoseMeanFails) {
  const Vec3 k(1.03, 0.97, 1.01), b(0.02, -0.01, 0.005), b1(2e-3, -1e-3, 1.5e-3);
  const std::size_t total = 7 * 100 + 6 * 401;
  CalibSession s;
  s.kind = SensorKind::gyr;
  auto push = [&](const Vec3& w) {
    const double T = 20.0 + 15.0 * static_cast<double>(s.y.size()) / static_cast<double>(total);
    s.t_s.push_back(static_cast<double>(s.y.size()) * 0.01);
    s.temp_c.push_back(T);
    s.y.push_back(k.asDiagonal() * w + b + b1 * (T - 25.0));
  };
  auto pose = [&] {
    StaticPose p;
    p.begin = s.y.size();
    for (int i = 0; i < 100; ++i) push(Vec3::Zero());
    p.end = s.y.size();
    s.poses.push_back(p);
  };
  pose();
  for (int t = 0; t < 6; ++t) {
    RotationSection r;
    r.begin = s.y.size();
    const double sign = t < 3 ? 1.0 : -1.0;
    for (int i = 0; i <= 400; ++i) push(sign * deg2rad(90.0) * Vec3::Unit(t % 3));
    r.end = s.y.size();
    r.told_rad = sign * deg2rad(360.0);
    r.axis_b = Vec3::Unit(t % 3);
    s.rotations.push_back(r);
    pose();
  }
  const CalibResult mean = make_calibrator("gyro_known_angle")->calibrate(s);
  ASSERT_TRUE(mean.status.is_ok()) << mean.status.message;
  EXPECT_GT((mean.model.A.diagonal() - k).norm(), 1e-3);
  const CalibResult temp = make_calibrator("gyro_known_angle", {{"temp_order", std::int64_t{1}}})->calibrate(s);
  ASSERT_TRUE(temp.status.is_ok()) << temp.status.message;
  EXPECT_LT((temp.model.A.diagonal() - k).norm(), 1e-9);
  const auto tb = calib::TempBias::of(temp);
  ASSERT_TRUE(tb.has_value());
  EXPECT_LT((tb->at(25.0) - b).norm(), 1e-12);
  EXPECT_LT((tb->b1 - b1).norm(), 1e-12);
}

TEST(GyroTempBias, RecoversLinearTemperatureCoefficientTo1e12AndRefusesNarrowSpan) {
  CalibSession s;
  s.kind = SensorKind::gyr;
  const Vec3 b0(0.01, -0.02, 0.03), b1(1e-3, -2e-3, 5e-4);
  for (int seg = 0; seg < 5; ++seg) {
    StaticPose p;
    p.begin = s.y.size();
    const double T = 20.0 + 2.5 * seg;
    for (int i = 0; i < 50; ++i) {
      s.y.push_back(b0 + b1 * (T - 25.0));
      s.temp_c.push_back(T);
      s.t_s.push_back(static_cast<double>(s.y.size()));
    }
    p.end = s.y.size();
    s.poses.push_back(p);
  }
  const CalibResult r = make_calibrator("gyro_temp_bias")->calibrate(s);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message;
  ASSERT_EQ(r.extra.size(), 1u);
  const auto& tb = r.extra[0].second;
  EXPECT_NEAR(tb[0], 25.0, 1e-12);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(tb[1 + a], b0(a), 1e-12);
    EXPECT_NEAR(tb[4 + a], b1(a), 1e-12);
  }
  for (auto& t : s.temp_c) t = 25.0 + 0.1 * (t - 25.0);  // 1 degC span
  const CalibResult n = make_calibrator("gyro_temp_bias")->calibrate(s);
  EXPECT_TRUE(n.status.is_failed());
  EXPECT_EQ(n.status.code, "insufficient_temperature_range");
}

TEST(StaticDetector, FindsTheHeldPosesOfASyntheticSession) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd(0.0, 0.01);
  std::vector<Vec3> y;
  const auto dirs = test::uniform_directions(15, 4);
  for (int p = 0; p < 15; ++p) {
    for (int i = 0; i < (p == 0 ? 3000 : 400); ++i) y.push_back(9.8 * dirs[static_cast<std::size_t>(p)] + test::draw_vec3(rng, nd));
    for (int i = 0; i < 150; ++i) y.push_back(9.8 * dirs[static_cast<std::size_t>(p)] + Vec3(3.0 * std::sin(0.1 * i), 2.0, -1.0) * std::sin(0.02 * i));
  }
  const auto poses = detect_static_intervals(y, {});
  EXPECT_EQ(poses.size(), 15u);
}

TEST(Coverage, UniformPointsFillTheHistogramAndAHemisphereLeavesHalfEmpty) {
  const auto d = test::uniform_directions(100000, 9);
  std::vector<Vec3> y(d.begin(), d.end());
  CoverageParams ea;
  ea.equal_area = true;  // equal-angle polar bins are too small for 1e5 points (E_N ≈ 280)
  EXPECT_EQ(coverage(y, ea).bins_empty, 0);
  std::vector<Vec3> h;
  for (const auto& v : d)
    if (v.z() > 0) h.push_back(v);
  const CoverageReport r = coverage(h);  // the linear sphere fit of clean points is exact: centre 0
  EXPECT_GE(r.bins_empty, 4000);
}

TEST(Coverage, EmptyCountOfUniformPointsIsWithinThreeSdOfExpectation) {
  for (std::size_t n : {std::size_t{1000}, std::size_t{5000}}) {
    const auto d = test::uniform_directions(n, 11);
    const CoverageReport r = coverage(d);
    // sd of the empty count is below sqrt(E_N) (negatively correlated bins).
    EXPECT_LT(std::abs(r.empty_excess), 3.0 * std::sqrt(r.expected_empty) + 1.0) << n;
  }
}

}  // namespace
}  // namespace imubench
