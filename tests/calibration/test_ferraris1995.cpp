#include <gtest/gtest.h>

#include "algorithms/calibration/ferraris1995.hpp"
#include "algorithms/registry.hpp"
#include "calibration/calib_test_util.hpp"

namespace imubench {
namespace {

double rel(const Mat3& a, const Mat3& b) { return (a - b).norm() / b.norm(); }

TEST(Ferraris1995, RecoversAccelerometerModelFromCleanSixPositionsTo1e10) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SensorModel truth = test::random_model(seed);
    const CalibSession s = test::six_position_session(truth, kStandardGravity);
    const auto cal = make_calibrator("ferraris1995");
    const CalibResult r = cal->calibrate(s);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message;
    EXPECT_LT(rel(r.model.A, truth.A), 1e-10);
    // column_mean bias equals the truth exactly on clean data (B = b 1^T).
    EXPECT_LT((r.model.b - truth.b).norm() / truth.b.norm(), 1e-10);
    ASSERT_TRUE(r.ferraris.has_value());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.ferraris->R_a.row(i).norm(), 1.0, 1e-12);
  }
}

TEST(Ferraris1995, ImucalDiagBiasAlsoExactOnCleanData) {
  const SensorModel truth = test::random_model(3);
  const CalibSession s = test::six_position_session(truth, 9.81);
  const CalibResult r = make_calibrator("ferraris1995", {{"bias_form", std::string("imucal_diag")}})->calibrate(s);
  ASSERT_TRUE(r.status.is_ok());
  EXPECT_LT((r.model.b - truth.b).norm() / truth.b.norm(), 1e-10);
}

// Gyro: a session with the six poses (gyro at rest = its bias + K_ga·a) and three 360-deg rotations
// about the body axes at a constant rate, acc sampled consistently. Trapezoid integration of a
// constant rate is exact.
CalibSession gyro_session(const SensorModel& acc, const SensorModel& gyr, const Mat3& Kga, double g) {
  CalibSession s;
  s.kind = SensorKind::gyr;
  s.ref_norm = g;
  const double dt = 0.01;
  auto push = [&](const Vec3& a_true, const Vec3& w_true) {
    s.t_s.push_back(static_cast<double>(s.y.size()) * dt);
    s.acc_y.push_back(acc.apply(a_true));
    s.y.push_back(gyr.apply(w_true) + Kga * a_true);
  };
  const char* labels[6] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  for (int k = 0; k < 6; ++k) {
    StaticPose p;
    p.begin = s.y.size();
    const Vec3 a = (k % 2 == 0 ? 1.0 : -1.0) * g * Vec3::Unit(k / 2);
    for (int i = 0; i < 40; ++i) push(a, Vec3::Zero());
    p.end = s.y.size();
    p.label = labels[k];
    s.poses.push_back(p);
  }
  const char* rot[3] = {"x_rot", "y_rot", "z_rot"};
  for (int j = 0; j < 3; ++j) {
    // Rotation about axis j while that axis points up: gravity stays along e_j, constant in body.
    RotationSection r;
    r.begin = s.y.size();
    const int n = 400;  // 400 intervals of 0.01 s = 4 s at 90 deg/s
    const Vec3 w = deg2rad(90.0) * Vec3::Unit(j);
    for (int i = 0; i <= n; ++i) push(g * Vec3::Unit(j), w);
    r.end = s.y.size();
    r.label = rot[j];
    s.rotations.push_back(r);
  }
  return s;
}

TEST(Ferraris1995, RecoversGyroscopeModelFromCleanRotationsTo1e9) {
  const SensorModel acc = test::random_model(11);
  const SensorModel gyr = test::random_model(12, 0.02, 0.5, 1.0, 0.02);
  Mat3 Kga;
  Kga << 0.001, -0.002, 0.0005, 0.0003, 0.001, -0.001, 0.002, 0.0, -0.0007;
  const CalibSession s = gyro_session(acc, gyr, Kga, kStandardGravity);
  // The endpoints of a constant-rate section carry the rate at t=0 and t=end: the trapezoid over
  // n intervals integrates exactly n·dt·w = 360 deg.
  const CalibResult r = make_calibrator("ferraris1995", {{"sensor", std::string("gyr")}})->calibrate(s);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message;
  EXPECT_LT(rel(r.model.A, gyr.A), 1e-9);
  EXPECT_LT((r.model.b - gyr.b).norm(), 1e-9);
  ASSERT_TRUE(r.ferraris.has_value());
  EXPECT_LT(rel(r.ferraris->K_ga, Kga), 1e-9);
}

TEST(Ferraris1995, MissingPoseFailsLoudly) {
  CalibSession s = test::six_position_session(test::random_model(1), kStandardGravity);
  s.poses.erase(s.poses.begin() + 3);
  const CalibResult r = make_calibrator("ferraris1995")->calibrate(s);
  EXPECT_TRUE(r.status.is_failed());
  EXPECT_EQ(r.status.code, "missing_pose");
  EXPECT_FALSE(r.model.valid);
}

TEST(Ferraris1995, SwappedLabelsFailLoudly) {
  CalibSession s = test::six_position_session(test::random_model(1), kStandardGravity);
  std::swap(s.poses[0].label, s.poses[1].label);  // x_p <-> x_a
  const CalibResult r = make_calibrator("ferraris1995")->calibrate(s);
  EXPECT_TRUE(r.status.is_failed());
  EXPECT_FALSE(r.model.valid);
}

TEST(Ferraris1995, NanSampleFailsWithBadInput) {
  CalibSession s = test::six_position_session(test::random_model(1), kStandardGravity);
  s.y[7].x() = std::nan("");
  const CalibResult r = make_calibrator("ferraris1995")->calibrate(s);
  EXPECT_TRUE(r.status.is_failed());
  EXPECT_EQ(r.status.code, "bad_input");
}

}  // namespace
}  // namespace imubench
