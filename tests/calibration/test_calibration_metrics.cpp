// Calibration scores (docs/studies/calibration.md#norm-only-methods-and-alignment, #configs):
// element error, Kabsch alignment, norm scores, parameter errors; and the label convention checked
// against the synthesizer's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <toml++/toml.h>

#include "algorithms/core/calibration_metrics.hpp"
#include "algorithms/core/conventions.hpp"
#include "calib_test_util.hpp"
#include "synth/synth.hpp"
#include "tests/support/random_draws.hpp"

namespace imubench {
namespace {

std::vector<ScoredPose> six_poses(const Mat3& R, double noise, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<ScoredPose> out;
  for (const char* l : {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"}) {
    ScoredPose p;
    p.label = l;
    Vec3 r;
    EXPECT_TRUE(six_position_reference(l, r));
    for (std::size_t k = 0; k < n; ++k) p.u.push_back(R * r + noise * test::draw_vec3(rng, nd));
    out.push_back(p);
  }
  return out;
}

TEST(CalibrationMetrics, SixPositionReferenceSigns) {
  Vec3 r;
  ASSERT_TRUE(six_position_reference("x_p", r));
  EXPECT_EQ(r, Vec3(1, 0, 0));
  ASSERT_TRUE(six_position_reference("y_a", r));
  EXPECT_EQ(r, Vec3(0, -1, 0));
  ASSERT_TRUE(six_position_reference("z_a", r));
  EXPECT_EQ(r, Vec3(0, 0, -1));
  EXPECT_FALSE(six_position_reference("pose_01", r));
  EXPECT_FALSE(six_position_reference("x_rot", r));
  EXPECT_FALSE(six_position_reference("w_p", r));
}

// The label convention must be the synthesizer's: its true specific force of pose x_p is +g on x.
TEST(CalibrationMetrics, LabelsMatchSynthTruthWithin2Deg) {
  auto src = toml::parse(R"(kind = "synth"
scenario = "calib_six_position"
preset = "ideal")");
  auto syn = toml::parse(R"([calib_six_position]
sets = 1
placement_sd_deg = 0.5)");
  const auto sc = synth::Scenario::from_toml(src, &syn, "test");
  const auto res = sc.generate(7, 1);
  ASSERT_TRUE(res.series.truth.has_value());
  int seen = 0;
  for (const auto& p : res.series.truth->poses) {
    Vec3 r;
    if (!six_position_reference(p.label, r)) continue;
    ++seen;
    EXPECT_GT(p.g_b.normalized().dot(r), std::cos(deg2rad(2.0))) << p.label;
  }
  EXPECT_EQ(seen, 6);
}

TEST(CalibrationMetrics, ElementErrorZeroOnExactPosesTo1e15) {
  const auto poses = six_poses(Mat3::Identity(), 0.0, 5, 1);
  EXPECT_LT(element_error(poses, Mat3::Identity(), ElementMetric::per_sample), 1e-15);
  EXPECT_LT(element_error(poses, Mat3::Identity(), ElementMetric::static_mean), 1e-15);
  EXPECT_LT(norm_error(poses, ElementMetric::per_sample), 1e-15);
}

// Per-sample element error of pure white noise sd σ: E sqrt(mean (n²)) → σ (mean over 18 cells).
TEST(CalibrationMetrics, PerSampleElementErrorIsNoiseSdWithin2Percent) {
  const double sd = 0.01;
  const auto poses = six_poses(Mat3::Identity(), sd, 20000, 2);
  EXPECT_NEAR(element_error(poses, Mat3::Identity(), ElementMetric::per_sample), sd, 0.02 * sd);
  EXPECT_LT(element_error(poses, Mat3::Identity(), ElementMetric::static_mean), 0.05 * sd);
}

// A worked example: a constant offset d on x in pose x_p only gives |d| / 18 (static mean).
TEST(CalibrationMetrics, StaticMeanWorkedExampleTo1e15) {
  auto poses = six_poses(Mat3::Identity(), 0.0, 3, 1);
  for (auto& u : poses[0].u) u.x() += 0.018;
  EXPECT_NEAR(element_error(poses, Mat3::Identity(), ElementMetric::static_mean), 0.001, 1e-15);
  EXPECT_NEAR(element_error(poses, Mat3::Identity(), ElementMetric::per_sample), 0.001, 1e-15);
}

TEST(CalibrationMetrics, KabschRecoversRandomRotationTo1e12) {
  const Mat3 R0 = misalignment_matrix(0.3, -0.2, 1.1);
  const auto rotated = six_poses(R0, 0.0, 2, 1);
  bool ok = false;
  const Mat3 R = six_position_alignment(rotated, &ok);
  EXPECT_TRUE(ok);
  EXPECT_LT((R - R0.transpose()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT(element_error(rotated, R, ElementMetric::per_sample), 1e-12);
  // Raw (unaligned) scoring sees the rotation.
  EXPECT_GT(element_error(rotated, Mat3::Identity(), ElementMetric::per_sample), 0.05);
  // The norm is rotation-invariant.
  EXPECT_LT(norm_error(rotated, ElementMetric::per_sample), 1e-12);
}

TEST(CalibrationMetrics, KabschIsProperOnReflectedData) {
  std::vector<Vec3> from{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, to{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  bool ok = false;
  const Mat3 R = kabsch_rotation(from, to, &ok);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(ok);
  std::vector<Vec3> one{{1, 0, 0}};
  kabsch_rotation(one, one, &ok);
  EXPECT_FALSE(ok);
}

TEST(CalibrationMetrics, NormScoresTo1e15) {
  std::vector<Vec3> u{{1.01, 0, 0}, {0, -0.99, 0}};
  EXPECT_NEAR(norm_rms(u), 0.01, 1e-15);
  // Fitted radius 1: the same; radius 2 halves every norm.
  EXPECT_NEAR(normalised_radius_rms(u), 0.01, 1e-15);
  std::vector<Vec3> v{{2.02, 0, 0}, {0, 1.98, 0}};
  EXPECT_NEAR(normalised_radius_rms(v, 2.0), 0.01, 1e-15);
  EXPECT_TRUE(std::isnan(norm_rms({})));
}

TEST(CalibrationMetrics, CalibrateSamplesInvertsTheModelTo1e12) {
  const SensorModel m = test::random_model(3);
  std::vector<Vec3> y;
  const auto dirs = test::uniform_directions(20, 4);
  for (const auto& d : dirs) y.push_back(m.apply(9.80665 * d));
  const auto u = calibrate_samples(m, y, 0, y.size(), 1.0 / 9.80665);
  ASSERT_EQ(u.size(), dirs.size());
  for (std::size_t k = 0; k < u.size(); ++k) EXPECT_LT((u[k] - dirs[k]).norm(), 1e-12);
  EXPECT_TRUE(calibrate_samples(m, y, 5, 5, 1.0).empty());
}

TEST(CalibrationMetrics, ParameterErrorsZeroForTruthAndSeeAPerturbation) {
  const SensorModel m = test::random_model(5);
  const ParamErrors z = parameter_errors(m, m);
  EXPECT_TRUE(z.ok);
  EXPECT_LT(z.scale_rel, 1e-12);
  EXPECT_LT(z.nonorth_rad, 1e-12);
  EXPECT_LT(z.misalign_rad, 1e-6);
  EXPECT_LT(z.bias, 1e-15);
  SensorModel::Parts p;
  ASSERT_FALSE(m.parts(p).is_failed());
  const SensorModel d = SensorModel::from_parameters(Vec3(p.s.x() * 1.01, p.s.y(), p.s.z()), p.alpha, p.beta + deg2rad(0.2),
                                                     p.gamma, p.phi + deg2rad(0.5), p.theta, p.psi, m.b + Vec3(0.1, 0, 0));
  const ParamErrors e = parameter_errors(d, m);
  EXPECT_NEAR(e.scale_rel, 0.01, 1e-9);
  EXPECT_NEAR(e.nonorth_rad, deg2rad(0.2), 1e-9);
  EXPECT_NEAR(e.misalign_rad, deg2rad(0.5), 1e-3 * deg2rad(0.5));
  EXPECT_NEAR(e.bias, 0.1, 1e-12);
  // A norm-only model (M not identified) reports no misalignment error.
  SensorModel n = d;
  n.identified[6] = n.identified[7] = n.identified[8] = false;
  EXPECT_TRUE(std::isnan(parameter_errors(n, m).misalign_rad));
  SensorModel bad = m;
  bad.valid = false;
  EXPECT_FALSE(parameter_errors(bad, m).ok);
}

}  // namespace
}  // namespace imubench
