// fusion_ahrs behaviour: the approximate inverse square root's accuracy, the start-up gain ramp,
// acceleration rejection with recovery, the gyroscope-range restart and the 6D heading hold (the
// per-sample agreement with x-io's library is test_fusion_ahrs_reference_data.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/fusion_ahrs.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"
#include "fusion/internals_check.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {
SignalOptions quiet(double fs) {
  SignalOptions o;
  o.fs_hz = fs;
  o.duration_s = 30.0;
  return o;
}
}  // namespace

TEST(FusionAhrs, IsRegisteredWithTheLibraryDefaults) {
  ASSERT_NE(find_algorithm("fusion_ahrs"), nullptr);
  const FusionAhrs::Params p = FusionAhrs::param_table().parse({}, "fusion_ahrs");
  EXPECT_EQ(p.gain, 0.5);
  EXPECT_EQ(p.acceleration_rejection, 90.0);
  EXPECT_EQ(p.magnetic_rejection, 90.0);
  EXPECT_EQ(p.recovery_trigger_period, 0.0);
  EXPECT_EQ(p.inverse_sqrt, FusionAhrs::Params::InverseSqrt::approximate);
}

// The library's start-up: the gain falls linearly from 10 to `gain` in 3 s; q_eb() stays a unit quaternion.
TEST(FusionAhrs, StartUpGainRampsLinearlyFrom10ToTheGainOver3s) {
  const double fs = 100.0;
  const ImuSeries s = make_static_series(0.3, -0.2, 1.0, quiet(fs));
  FusionAhrs f({});
  f.reset(fs, nullptr);
  for (std::size_t k = 0; k < s.size(); ++k) {
    f.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
    const double t = static_cast<double>(k + 1) / fs;
    if (t < 2.99) {
      EXPECT_NEAR(f.internals().ramped_gain, 10.0 - 9.5 / 3.0 * t, 1e-4) << "t=" << t;
      EXPECT_TRUE(f.internals().startup);
    }
    if (t > 3.01) {
      EXPECT_EQ(f.internals().ramped_gain, 0.5);
      EXPECT_FALSE(f.internals().startup);
    }
    ASSERT_NEAR(f.q_eb().norm(), 1.0, 1e-12);
  }
  // The high start-up gain has converged the attitude from the identity within the ramp.
  EXPECT_LT(rad2deg(quat_angle_between(f.q_eb(), s.truth->q_eb.back())), 0.5);
}

// 1/√x to within 6.6e-4 relative over 12 decades (the library's tuned constants), exact 1/√x with
// inverse_sqrt = exact: a static MARG run at both settings ends at the same attitude within 0.1 deg.
TEST(FusionAhrs, ApproximateAndExactInverseSqrtAgreeOnAStaticAttitude) {
  double worst = 0.0;
  for (double e = -6.0; e <= 6.0; e += 1e-4) {
    const float x = static_cast<float>(std::pow(10.0, e));
    std::int32_t i;
    std::memcpy(&i, &x, sizeof i);
    i = 0x5F1F1412 - (i >> 1);
    float y;
    std::memcpy(&y, &i, sizeof y);
    y = y * (1.69000231f - 0.714158168f * x * y * y);
    worst = std::max(worst, std::abs(double(y) * std::sqrt(double(x)) - 1.0));
  }
  std::printf("approximate inverse square root: largest relative error %.3g\n", worst);
  EXPECT_LT(worst, 6.6e-4);
  const ImuSeries s = make_static_series(0.3, -0.2, 1.0, quiet(100.0));
  FusionAhrs::Params exact;
  exact.inverse_sqrt = FusionAhrs::Params::InverseSqrt::exact;
  const Quat a = FusionAhrs({}).run(s).q_eb.back(), b = FusionAhrs(exact).run(s).q_eb.back();
  EXPECT_LT(rad2deg(quat_angle_between(a, b)), 0.1);
  EXPECT_LT(rad2deg(quat_angle_between(b, s.truth->q_eb.back())), 0.1);
}

// Rejection 10 deg, recovery 5 s: from 10 s to 25 s the accelerometer reads an extra 5.66 m/s² along
// body x (30 deg off gravity). It is ignored (inclination held) until the recovery period has run
// out, then used again (the estimate follows the false gravity); without rejection it is never ignored.
TEST(FusionAhrs, AccelerationRejectionIgnoresTheAccelerometerThenRecoversAfterThePeriod) {
  const double fs = 100.0;
  SignalOptions o = quiet(fs);
  o.duration_s = 30.0;
  ImuSeries s = make_static_series(0.0, 0.0, 0.5, o);
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.t_s[k] >= 10.0 && s.t_s[k] < 25.0) s.acc_b[k] += Vec3(9.81 * std::tan(deg2rad(30.0)), 0.0, 0.0);
  FusionAhrs::Params p;
  p.acceleration_rejection = 10.0;
  p.recovery_trigger_period = 5.0;
  FusionAhrs f(p), off({});
  f.reset(fs, nullptr), off.reset(fs, nullptr);
  double held_err = 0.0, off_err = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    f.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
    off.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
    const double t = s.t_s[k];
    if (t > 10.05 && t < 14.9) {
      EXPECT_TRUE(f.internals().accelerometer_ignored) << "t=" << t;
      held_err = std::max(held_err, rad2deg(attitude_error(f.q_eb(), s.truth->q_eb[k]).inclination_rad));
      off_err = std::max(off_err, rad2deg(attitude_error(off.q_eb(), s.truth->q_eb[k]).inclination_rad));
    }
    if (t > 15.005 && t < 15.2) {
      EXPECT_TRUE(f.internals().acceleration_recovery) << "t=" << t;
    }
    if (t > 15.005 && t < 24.9) {
      EXPECT_FALSE(f.internals().accelerometer_ignored) << "t=" << t;
    }
    EXPECT_FALSE(off.internals().accelerometer_ignored);
  }
  std::printf("inclination error in the first 5 s of the disturbance: %.3f deg rejected, %.3f deg without\n", held_err, off_err);
  EXPECT_LT(held_err, 0.1);
  EXPECT_GT(off_err, 10.0);
}

TEST(FusionAhrs, GyroscopeRangeExceededRestartsTheStartUpRamp) {
  const double fs = 100.0;
  ImuSeries s = make_static_series(0.0, 0.0, 0.0, quiet(fs));
  s.gyr_b[1000] = Vec3(deg2rad(600.0), 0.0, 0.0);
  FusionAhrs::Params p;
  p.gyroscope_range = 500.0;
  FusionAhrs f(p);
  f.reset(fs, nullptr);
  for (std::size_t k = 0; k <= 1000; ++k) f.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
  EXPECT_TRUE(f.internals().startup);
  EXPECT_TRUE(f.internals().angular_rate_recovery);
  EXPECT_NEAR(f.internals().ramped_gain, 10.0 - 9.5 / 3.0 / fs, 1e-5);
}

// Without a magnetometer the heading is held at zero in the native NWU frame during start-up:
// q_ENU's yaw is +90 deg there, whatever the attitude.
TEST(FusionAhrs, Imu6dHoldsTheHeadingAtZeroDuringStartUp) {
  const double fs = 100.0;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.3, -0.2, 1.0), Vec3(0.2, -0.1, 0.3), quiet(fs));
  FusionAhrs::Params p;
  p.mode = SensorMode::six_d;
  FusionAhrs f(p);
  f.reset(fs, nullptr);
  for (std::size_t k = 0; k < 250; ++k) {
    f.update(s.gyr_b[k], s.acc_b[k], nullptr, s.dt(k));
    const Quat q = f.q_eb();
    const double yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
    EXPECT_NEAR(rad2deg(yaw), 90.0, 1e-3) << "sample " << k;
  }
}

// The typed internals are what diagnostics() lists (flags as 1 or 0), during start-up and after it.
TEST(FusionAhrs, TypedInternalsAgreeWithTheNameValueView) {
  const double fs = 100.0;
  const ImuSeries s = make_constant_rate_series(quat_from_euler_zyx(0.3, -0.2, 1.0), Vec3(0.2, -0.1, 0.3), quiet(fs));
  FusionAhrs f({});
  f.reset(fs, nullptr);
  for (std::size_t k = 0; k < s.size(); ++k) {
    f.update(s.gyr_b[k], s.acc_b[k], &s.mag_b[k], s.dt(k));
    if (k != 100 && k + 1 != s.size()) continue;
    const FusionAhrs::Internals in = f.internals();
    EXPECT_EQ(in.startup, k == 100) << "sample " << k;
    EXPECT_LT(in.acceleration_error_deg, 1.0) << "sample " << k;
    EXPECT_LT(in.magnetic_error_deg, 1.0) << "sample " << k;
    expect_diagnostics(f, {{"ramped_gain", in.ramped_gain},
                           {"startup", in.startup},
                           {"angular_rate_recovery", in.angular_rate_recovery},
                           {"acceleration_error_deg", in.acceleration_error_deg},
                           {"accelerometer_ignored", in.accelerometer_ignored},
                           {"acceleration_recovery", in.acceleration_recovery},
                           {"magnetic_error_deg", in.magnetic_error_deg},
                           {"magnetometer_ignored", in.magnetometer_ignored},
                           {"magnetic_recovery", in.magnetic_recovery}});
  }
}
