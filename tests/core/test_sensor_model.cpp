#include <gtest/gtest.h>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/sensor_model.hpp"

namespace imubench {
namespace {

TEST(SensorModel, ParametersRoundTripThroughLqSplitTo1e12) {
  const Eigen::Vector3d s(1.02, 0.97, 1.05), b(0.1, -0.2, 0.3);
  const double a = deg2rad(90.5), be = deg2rad(89.2), g = deg2rad(90.8);
  const double phi = deg2rad(1.5), th = deg2rad(-0.7), psi = deg2rad(2.0);
  const SensorModel m = SensorModel::from_parameters(s, a, be, g, phi, th, psi, b);
  SensorModel::Parts p{};
  ASSERT_TRUE(m.parts(p).is_ok());
  EXPECT_NEAR((p.s - s).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.alpha, a, 1e-12);
  EXPECT_NEAR(p.beta, be, 1e-12);
  EXPECT_NEAR(p.gamma, g, 1e-12);
  EXPECT_NEAR(p.phi, phi, 1e-12);
  EXPECT_NEAR(p.theta, th, 1e-12);
  EXPECT_NEAR(p.psi, psi, 1e-12);
  const Eigen::Vector3d u(0.3, -9.7, 1.1);
  EXPECT_NEAR((m.invert(m.apply(u)) - u).norm(), 0.0, 1e-12);
}

TEST(SensorModel, ImproperAxesAreAFailedStatusNeverForced) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(2, 2) = -1.0;
  const SensorModel m = SensorModel::from_affine(A, Eigen::Vector3d::Zero());
  EXPECT_FALSE(m.valid);
  SensorModel::Parts p{};
  const Status st = m.parts(p);
  EXPECT_TRUE(st.is_failed());
  EXPECT_EQ(st.code, "improper_axes");
}

TEST(SensorModel, NonOrthogonalityMatrixHasUnitRowsAndTheGivenAngles) {
  const double a = deg2rad(88.0), b = deg2rad(91.0), g = deg2rad(89.5);
  const Eigen::Matrix3d T = nonorthogonality_matrix(a, b, g);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(T.row(i).norm(), 1.0, 1e-15);
  EXPECT_NEAR(std::acos(T.row(0).dot(T.row(1))), a, 1e-12);
  EXPECT_NEAR(std::acos(T.row(0).dot(T.row(2))), b, 1e-12);
  EXPECT_NEAR(std::acos(T.row(1).dot(T.row(2))), g, 1e-12);
}

}  // namespace
}  // namespace imubench
