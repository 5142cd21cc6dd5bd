// docs/studies/calibration.md#roc-tuning, #plug-in-policy: the ROC of the empty-bin indicator, and
// the plug-in of the tuned thresholds (CalibSession::coverage_thresholds) under the three coverage
// policies.
#include <gtest/gtest.h>

#include "algorithms/calibration/coverage.hpp"
#include "calib_test_util.hpp"

namespace imubench {
namespace {

TEST(CoverageRoc, SeparatedToySetGivesAucOneAndTheSeparatingThreshold) {
  const CoverageRoc r = coverage_roc({1, 2, 3, 4}, {false, false, true, true});
  EXPECT_DOUBLE_EQ(r.auc, 1.0);
  EXPECT_DOUBLE_EQ(r.threshold, 3.0);
  EXPECT_DOUBLE_EQ(r.tpr, 1.0);
  EXPECT_DOUBLE_EQ(r.fpr, 0.0);
}

TEST(CoverageRoc, InterleavedToySetGivesTheMannWhitneyAucTo1e15) {
  // Positives 2, 4, 6 over negatives 1, 3, 5: 6 of 9 pairs ordered.
  const CoverageRoc r = coverage_roc({1, 2, 3, 4, 5, 6}, {false, true, false, true, false, true});
  EXPECT_NEAR(r.auc, 6.0 / 9.0, 1e-15);
  EXPECT_EQ(r.n_pos, 3u);
  EXPECT_EQ(r.n_neg, 3u);
  EXPECT_EQ(r.curve.size(), 6u);
}

TEST(CoverageRoc, TiesCountHalf) {
  EXPECT_DOUBLE_EQ(coverage_roc({5, 5}, {true, false}).auc, 0.5);
  EXPECT_NEAR(coverage_roc({5, 5, 7}, {true, false, true}).auc, 0.75, 1e-15);
}

TEST(CoverageRoc, OneClassOnlyGivesNoThreshold) {
  const CoverageRoc r = coverage_roc({1, 2, 3}, {false, false, false});
  EXPECT_TRUE(std::isnan(r.auc));
  EXPECT_TRUE(std::isnan(r.threshold));
}

// 2000 clean magnetometer samples: full sphere (~6230 of 8000 bins empty, E_N) or a 30-deg cap
// (> 6800 empty); bucket threshold 6500 at N = 2000 separates them.
CalibSession mag_session(bool capped) {
  const SensorModel truth = test::random_model(11, 0.05, 2.0, 2.0, 10.0);
  CalibSession s;
  s.kind = SensorKind::mag;
  s.ref_norm = kDefaultFieldUt;
  for (const auto& d : test::uniform_directions(40000, 3))
    if ((!capped || d.z() > std::cos(deg2rad(30.0))) && s.y.size() < 2000) s.y.push_back(truth.apply(kDefaultFieldUt * d));
  s.t_s.resize(s.y.size());
  for (std::size_t k = 0; k < s.t_s.size(); ++k) s.t_s[k] = 0.025 * static_cast<double>(k);
  s.coverage_thresholds = {{300, 7700}, {2000, 6500}};
  return s;
}

TEST(CoveragePlugin, CappedSphereWarnsUnderWarnAndIsRefusedUnderRefuse) {
  const CalibSession s = mag_session(true);
  const CalibResult w = make_calibrator("camps2009", {{"sensor", std::string("mag")}})->calibrate(s);
  EXPECT_EQ(w.status.level, Status::Level::warning);
  EXPECT_EQ(w.status.code, "poor_coverage");
  EXPECT_TRUE(w.model.valid);
  EXPECT_DOUBLE_EQ(w.coverage.threshold, 6500.0);
  const CalibResult r =
      make_calibrator("camps2009", {{"sensor", std::string("mag")}, {"coverage_policy", std::string("refuse")}})->calibrate(s);
  EXPECT_TRUE(r.status.is_failed());
  EXPECT_EQ(r.status.code, "poor_coverage");
  EXPECT_FALSE(r.model.valid);
  const CalibResult o =
      make_calibrator("camps2009", {{"sensor", std::string("mag")}, {"coverage_policy", std::string("off")}})->calibrate(s);
  EXPECT_NE(o.status.code, "poor_coverage");
}

TEST(CoveragePlugin, FullSpherePassesUnderRefuse) {
  const CalibSession s = mag_session(false);
  const CalibResult r =
      make_calibrator("camps2009", {{"sensor", std::string("mag")}, {"coverage_policy", std::string("refuse")}})->calibrate(s);
  EXPECT_TRUE(r.status.is_ok()) << r.status.str() << " " << r.status.message;
  EXPECT_TRUE(r.coverage.passed);
  EXPECT_LT(r.coverage.bins_empty, 6500);
}

}  // namespace
}  // namespace imubench
