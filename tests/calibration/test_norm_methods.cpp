// Registry-looped behaviour of the norm-only calibrators (docs/studies/calibration.md#tests, items
// 1 and 3): clean recovery of a known model, loud failures on degenerate data.
#include <gtest/gtest.h>

#include <set>

#include "algorithms/registry.hpp"
#include "calibration/calib_test_util.hpp"

namespace imubench {
namespace {

using test::gram_error;
using test::norm_methods;

const std::set<std::string> kAccOnly{"lotters1998", "skog2006", "fong2008", "frosio2009"};

SensorModel truth_for(const std::string& name, std::uint64_t seed, bool mag) {
  SensorModel m = mag ? test::random_model(seed, 0.05, 2.0, 2.0, 10.0) : test::random_model(seed);
  if (name == "lotters1998") {  // its own class: scale + bias only
    SensorModel::Parts p{};
    (void)m.parts(p);
    m.A = p.S;
  }
  return m;
}

class NormMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(NormMethod, RecoversAccModelFrom200CleanPosesTo1e8) {
  const std::string name = GetParam();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const SensorModel truth = truth_for(name, seed, false);
    const CalibSession s = test::pose_session(truth, kStandardGravity, test::uniform_directions(200, seed + 100));
    const CalibResult r = make_calibrator(name)->calibrate(s);
    ASSERT_FALSE(r.status.is_failed()) << name << ": " << r.status.code << " " << r.status.message;
    ASSERT_TRUE(r.model.valid);
    EXPECT_LT(gram_error(r.model, truth), 1e-8) << name;
    EXPECT_LT((r.model.b - truth.b).norm(), 1e-8 * kStandardGravity) << name;
    // S and T after LQ (M is not identified by a norm method).
    SensorModel::Parts pe{}, pt{};
    (void)r.model.parts(pe);
    (void)truth.parts(pt);
    EXPECT_LT((pe.s - pt.s).norm(), 1e-7) << name;
    EXPECT_LT((pe.T - pt.T).norm(), 1e-7) << name;
    EXPECT_FALSE(r.model.identified[6]) << name << " cannot identify the misalignment";
  }
}

TEST_P(NormMethod, RecoversMagModelFrom2000CleanSamplesOrRefusesMag) {
  const std::string name = GetParam();
  const SensorModel truth = truth_for(name, 7, true);
  CalibSession s;
  s.kind = SensorKind::mag;
  s.ref_norm = kDefaultFieldUt;
  for (const auto& d : test::uniform_directions(2000, 77)) {
    s.y.push_back(truth.apply(kDefaultFieldUt * d));
    s.t_s.push_back(static_cast<double>(s.y.size()) * 0.025);
  }
  const CalibResult r = make_calibrator(name)->calibrate(s);
  if (kAccOnly.count(name)) {
    EXPECT_TRUE(r.status.is_failed());
    EXPECT_EQ(r.status.code, "bad_input");
    EXPECT_FALSE(r.model.valid);
    return;
  }
  ASSERT_FALSE(r.status.is_failed()) << name << ": " << r.status.code << " " << r.status.message;
  EXPECT_LT(gram_error(r.model, truth), 1e-8) << name;
  EXPECT_LT((r.model.b - truth.b).norm(), 1e-8 * kDefaultFieldUt) << name;
}

TEST_P(NormMethod, PointsOnOnePlaneFailWithDegenerateGeometry) {
  const std::string name = GetParam();
  const SensorModel truth = truth_for(name, 2, false);
  std::vector<Vec3> dirs;
  for (int k = 0; k < 60; ++k) dirs.push_back(Vec3(std::cos(0.1 * k), std::sin(0.1 * k), 0.0));
  const CalibResult r = make_calibrator(name)->calibrate(test::pose_session(truth, kStandardGravity, dirs));
  EXPECT_TRUE(r.status.is_failed()) << name;
  EXPECT_FALSE(r.status.code.empty());
  EXPECT_FALSE(r.model.valid);
}

TEST_P(NormMethod, FewerPosesThanParametersFail) {
  const std::string name = GetParam();
  const CalibSession s = test::pose_session(truth_for(name, 2, false), kStandardGravity, test::uniform_directions(5, 3));
  const CalibResult r = make_calibrator(name)->calibrate(s);
  EXPECT_TRUE(r.status.is_failed()) << name;
  EXPECT_EQ(r.status.code, "too_few_poses") << name;
  EXPECT_FALSE(r.model.valid);
}

TEST_P(NormMethod, NanSampleFailsWithBadInput) {
  const std::string name = GetParam();
  CalibSession s = test::pose_session(truth_for(name, 2, false), kStandardGravity, test::uniform_directions(50, 3));
  s.y[10].y() = std::nan("");
  s.poses[10].mean.y() = std::nan("");
  const CalibResult r = make_calibrator(name)->calibrate(s);
  EXPECT_TRUE(r.status.is_failed()) << name;
  EXPECT_EQ(r.status.code, "bad_input") << name;
}

TEST_P(NormMethod, ThirtyDegreeCapIsRefusedByTheCoverageCheck) {
  const std::string name = GetParam();
  if (kAccOnly.count(name)) GTEST_SKIP() << "accelerometer-only";
  const SensorModel truth = truth_for(name, 4, true);
  CalibSession s;
  s.kind = SensorKind::mag;
  s.ref_norm = kDefaultFieldUt;
  for (const auto& d : test::uniform_directions(20000, 5))
    if (d.z() > std::cos(deg2rad(30.0)) && s.y.size() < 2000) s.y.push_back(truth.apply(kDefaultFieldUt * d));
  const CalibResult r = make_calibrator(name, {{"coverage_policy", std::string("refuse")}, {"coverage_threshold", 6000.0}})->calibrate(s);
  EXPECT_TRUE(r.status.is_failed()) << name;
  EXPECT_EQ(r.status.code, "poor_coverage") << name;
  EXPECT_TRUE(r.coverage.computed);
  EXPECT_GT(r.coverage.bins_empty, 6000);
}

INSTANTIATE_TEST_SUITE_P(Registry, NormMethod, ::testing::ValuesIn(norm_methods()),
                         [](const auto& info) { return info.param; });

TEST(NormMethods, FourteenAreRegistered) { EXPECT_EQ(norm_methods().size(), 14u); }

TEST(Twostep2002, BiasOnlyRecoversTheBiasOfItsOwnClassTo1e8) {
  SensorModel truth;
  truth.b = Vec3(3.0, -5.0, 8.0);
  CalibSession s;
  s.kind = SensorKind::mag;
  s.ref_norm = kDefaultFieldUt;
  for (const auto& d : test::uniform_directions(2000, 9)) s.y.push_back(truth.apply(kDefaultFieldUt * d));
  const CalibResult r = make_calibrator("twostep2002", {{"variant", std::string("bias_only")}})->calibrate(s);
  ASSERT_FALSE(r.status.is_failed()) << r.status.message;
  EXPECT_LT((r.model.b - truth.b).norm(), 1e-8 * kDefaultFieldUt);
  EXPECT_FALSE(r.model.identified[0]);
}

TEST(Renaudin2010, EqualsBonnet2009AtZeroNoiseTo1e10) {
  const SensorModel truth = test::random_model(5, 0.05, 2.0, 2.0, 10.0);
  CalibSession s;
  s.kind = SensorKind::mag;
  s.ref_norm = kDefaultFieldUt;
  for (const auto& d : test::uniform_directions(2000, 19)) s.y.push_back(truth.apply(kDefaultFieldUt * d));
  const CalibResult a = make_calibrator("renaudin2010", {{"noise_var", 0.0}})->calibrate(s);
  const CalibResult b = make_calibrator("bonnet2009")->calibrate(s);
  ASSERT_TRUE(a.model.valid && b.model.valid);
  EXPECT_LT((a.model.A - b.model.A).norm() / b.model.A.norm(), 1e-10);
  EXPECT_LT((a.model.b - b.model.b).norm() / kDefaultFieldUt, 1e-10);
}

TEST(NormMethods, SolverCrossCheckSubplexAgreesWithLm) {
  const SensorModel truth = test::random_model(8);
  const CalibSession s = test::pose_session(truth, kStandardGravity, test::uniform_directions(100, 8));
  const CalibResult lm = make_calibrator("camps2009")->calibrate(s);
  const CalibResult sp = make_calibrator("camps2009", {{"solver", std::string("bobyqa")}})->calibrate(s);
  ASSERT_TRUE(lm.model.valid);
  ASSERT_FALSE(sp.status.is_failed()) << sp.status.message;
  EXPECT_LT(gram_error(sp.model, lm.model), 1e-5);
}

}  // namespace
}  // namespace imubench
