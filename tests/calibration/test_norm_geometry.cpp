// Norm-only calibrators on the geometries of the thesis's study
// (docs/studies/calibration.md#solvers, #configs, #tests items 1-3): six positions (24 labelled
// poses of four sets) return their fit with warning{ill_conditioned}; noisy random poses recover a
// known model; twostep2002's full step 1 works with a constant reference norm.
#include <gtest/gtest.h>

#include <random>

#include "algorithms/calibration/norm_method.hpp"
#include "algorithms/registry.hpp"
#include "calibration/calib_test_util.hpp"
#include "tests/support/random_draws.hpp"

namespace imubench {
namespace {

using test::gram_error;
using test::norm_methods;

/// Four six-position sets pooled as the study pools them (24 labelled poses), placement error
/// 0.5 deg and 5 mg sample noise: the training data of calib_acc_6pos.
CalibSession four_six_position_sets(const SensorModel& m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const double g = kStandardGravity, noise = 0.005 * g, place = deg2rad(0.5);
  const char* labels[6] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  CalibSession s;
  s.kind = SensorKind::acc;
  s.ref_norm = g;
  for (int set = 0; set < 4; ++set)
    for (int k = 0; k < 6; ++k) {
      Vec3 d = (k % 2 == 0 ? 1.0 : -1.0) * Vec3::Unit(k / 2);
      d = (d + place * test::draw_vec3(rng, nd)).normalized();
      StaticPose p;
      p.begin = s.y.size();
      for (int i = 0; i < 200; ++i) {
        s.y.push_back(m.apply(g * d) + noise * test::draw_vec3(rng, nd));
        s.t_s.push_back(0.025 * static_cast<double>(s.y.size()));
      }
      p.end = s.y.size();
      p.label = labels[k];
      Vec3 mean = Vec3::Zero();
      for (std::size_t i = p.begin; i < p.end; ++i) mean += s.y[i];
      p.mean = mean / static_cast<double>(p.end - p.begin);
      s.poses.push_back(p);
    }
  return s;
}

class NormGeometry : public ::testing::TestWithParam<std::string> {};

TEST_P(NormGeometry, SixPositionsReturnTheFitWithIllConditionedWarning) {
  const std::string name = GetParam();
  const SensorModel truth = test::random_model(31);
  const CalibResult r = make_calibrator(name)->calibrate(four_six_position_sets(truth, 32));
  if (name == "lotters1998") {  // six parameters: six directions determine S and b
    EXPECT_TRUE(r.status.is_ok()) << r.status.code << " " << r.status.message;
    return;
  }
  if (name == "dorveaux2009") {  // stalls (see Dorveaux2009.SixPositionsStall...): fails with the reason
    EXPECT_TRUE(r.status.is_failed());
    EXPECT_EQ(r.status.code, "no_convergence");
    EXPECT_NE(r.status.message.find("6 distinct directions"), std::string::npos) << r.status.message;
    EXPECT_FALSE(r.model.valid);
    return;
  }
  ASSERT_FALSE(r.status.is_failed()) << name << ": " << r.status.code << " " << r.status.message;
  EXPECT_EQ(r.status.level, Status::Level::warning) << name;
  EXPECT_EQ(r.status.code, "ill_conditioned") << name << ": " << r.status.message;
  EXPECT_TRUE(r.model.valid);
}

TEST_P(NormGeometry, FiftyNoisyPosesRecoverTheGramMatrixTo1e3AndBiasTo3mg) {
  const std::string name = GetParam();
  if (name == "lotters1998") GTEST_SKIP() << "scale + bias only: the cross-axis truth is outside its class";
  std::mt19937_64 rng(41);
  std::normal_distribution<double> nd(0.0, 1.0);
  const SensorModel truth = test::random_model(42);
  const double g = kStandardGravity;
  CalibSession s = test::pose_session(truth, g, test::uniform_directions(50, 43));
  for (auto& p : s.poses) {  // a 100-sample mean of 5 mg noise: 0.5 mg per axis
    p.mean += 0.0005 * g * test::draw_vec3(rng, nd);
    s.y[p.begin] = p.mean;
  }
  const CalibResult r = make_calibrator(name)->calibrate(s);
  ASSERT_TRUE(r.status.is_ok()) << name << ": " << r.status.code << " " << r.status.message;
  EXPECT_LT(gram_error(r.model, truth), 1e-3) << name;
  EXPECT_LT((r.model.b - truth.b).norm(), 0.003 * g) << name;
}

INSTANTIATE_TEST_SUITE_P(Registry, NormGeometry, ::testing::ValuesIn(norm_methods()),
                         [](const auto& info) { return info.param; });

TEST(Dorveaux2009, SixPositionsStallAtContractionAbove0999ButConvergeAfter1e4Iterations) {
  const SensorModel truth = test::random_model(31);
  const CalibSession six = four_six_position_sets(truth, 32);
  const CalibResult r = make_calibrator("dorveaux2009")->calibrate(six);
  ASSERT_EQ(r.status.code, "no_convergence");
  const auto at = r.status.message.find("shrinking by ");
  ASSERT_NE(at, std::string::npos) << r.status.message;
  const double rho = std::stod(r.status.message.substr(at + 13));
  EXPECT_GT(rho, 0.999) << "a slow linear mode, not a divergence: " << r.status.message;
  EXPECT_LT(rho, 1.0);
  // The same data iterated long enough reach the fixed point (so it exists, set by the placement
  // error alone), and well-spread poses converge within dorveaux2009's 500 iterations
  // (docs/studies/calibration.md#dorveaux2009).
  const CalibResult longer =
      make_calibrator("dorveaux2009", {{"max_iterations", 100000}, {"tolerance", 1e-10}})->calibrate(six);
  ASSERT_FALSE(longer.status.is_failed()) << longer.status.message;
  EXPECT_EQ(longer.status.code, "ill_conditioned");
  EXPECT_GT(longer.iterations, 10000);
  const CalibResult spread =
      make_calibrator("dorveaux2009")->calibrate(test::pose_session(truth, kStandardGravity, test::uniform_directions(30, 3)));
  ASSERT_TRUE(spread.status.is_ok()) << spread.status.message;
  EXPECT_LT(spread.iterations, 500);
}

TEST(NormGeometry, DistinctDirectionsCountsSixPositionsAsSix) {
  std::vector<Vec3> y;
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 4; ++i) y.push_back(Vec3(0.1, -0.2, 0.3) + (k % 2 ? -1.0 : 1.0) * Vec3::Unit(k / 2) + 1e-3 * Vec3::Constant(i));
  EXPECT_EQ(calib::distinct_directions(y), 6u);
  EXPECT_EQ(calib::distinct_directions(test::uniform_directions(200, 3)), calib::kDirectionCap);
}

TEST(Twostep2002, NoisyMagnetometerSphereRecoversTheModelLikeCamps2009To1e3) {
  // The defect of the printed centred step with a constant norm: E = -I fits any data, so every
  // noisy run failed with non_pd_quadric. The homogeneous step 1 must give camps2009's minimum.
  std::mt19937_64 rng(51);
  std::normal_distribution<double> nd(0.0, 1.0);
  const SensorModel truth = test::random_model(52, 0.05, 2.0, 2.0, 10.0);
  CalibSession s;
  s.kind = SensorKind::mag;
  s.ref_norm = kDefaultFieldUt;
  for (const auto& d : test::uniform_directions(4000, 53)) s.y.push_back(truth.apply(kDefaultFieldUt * d) + 0.3 * test::draw_vec3(rng, nd));
  const CalibResult t = make_calibrator("twostep2002")->calibrate(s);
  const CalibResult c = make_calibrator("camps2009")->calibrate(s);
  ASSERT_TRUE(t.status.is_ok()) << t.status.code << " " << t.status.message;
  ASSERT_TRUE(c.model.valid);
  EXPECT_LT(gram_error(t.model, truth), 1e-3);
  EXPECT_LT((t.model.b - truth.b).norm(), 0.05);  // uT, of a 10 uT hard iron
  EXPECT_LT(gram_error(t.model, c.model), 1e-3);
  EXPECT_NE(t.status.message.find("twostep step 1"), std::string::npos) << "step 2 must start from step 1";
}

}  // namespace
}  // namespace imubench
