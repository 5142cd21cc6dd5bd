// BROAD regression: every filter here runs as `imubench apply` runs it (make_filter(name, params)
// ->run(series): reset without an attitude, the start chosen by the filter's own `init`), scored
// with the benchmark's metric, per trial:
//  - madgwick and mahony in the C code's compatibility form from the BROAD example code's start
//    reproduce BROAD's published per-trial errors (broad/reference/results_*_average_rmse.json);
//  - vqf at its defaults scores what the authors' library scores (its outputs in
//    ../shared/reference/vqf/), and fusion_ahrs at its defaults what x-io's library scores
//    (../shared/reference/fusion/); the per-sample agreement is in test_*_reference_data.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "algorithms/core/orientation_metrics.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/dataset.hpp"
#include "fusion/reference_outputs.hpp"
#include "support/test_support.hpp"

using namespace imubench;

namespace {
// The BROAD protocol: raw data, 9D unless the params say otherwise, the metric over the movement
// samples without heading alignment.
OrientationRmse run_broad(const std::string& filter, const ParamSet& ps, const datasets::Recording& rec) {
  const FilterOutput out = make_filter(filter, ps)->run(rec.series, true, false);
  return broad_rmse(out.q_eb, rec.series.truth->q_eb, rec.series.truth->active, false);
}

OrientationRmse score(const std::vector<Quat>& q, const datasets::Recording& rec) {
  return broad_rmse(q, rec.series.truth->q_eb, rec.series.truth->active, false);
}

nlohmann::json reference(const std::string& file) {
  std::ifstream in(test::data_root() / "broad/reference" / file);
  return nlohmann::json::parse(in);
}

// |ours − theirs| per component, the largest of the three.
double largest_difference(const OrientationRmse& a, const OrientationRmse& b) {
  return std::max(
      {std::abs(a.total_deg - b.total_deg), std::abs(a.heading_deg - b.heading_deg), std::abs(a.inclination_deg - b.inclination_deg)});
}

void print(const char* what, const std::string& id, const OrientationRmse& ours, const OrientationRmse& ref) {
  std::printf("%s %s total %.4f (ref %.4f) heading %.4f (%.4f) incl %.4f (%.4f)\n", what, id.c_str(), ours.total_deg, ref.total_deg,
              ours.heading_deg, ref.heading_deg, ours.inclination_deg, ref.inclination_deg);
}

void check_published(const std::string& filter, const ParamSet& ps, const std::string& ref_file, double tol_deg) {
  const auto ref = reference(ref_file);
  auto ds = datasets::make_dataset("broad");
  int n = 0;
  double worst = 0.0;
  for (const auto& id : ds->recordings()) {
    const auto& tr = ref.at("trials").at(id).at("tagp_parameters");
    OrientationRmse pub;
    pub.total_deg = tr.at("total_rmse_deg").get<double>();
    pub.heading_deg = tr.at("heading_rmse_deg").get<double>();
    pub.inclination_deg = tr.at("inclination_rmse_deg").get<double>();
    const OrientationRmse r = run_broad(filter, ps, ds->load(id));
    print(filter.c_str(), id, r, pub);
    EXPECT_LT(largest_difference(r, pub), tol_deg) << filter << " " << id;
    worst = std::max(worst, largest_difference(r, pub));
    ++n;
  }
  EXPECT_EQ(n, 9);
  std::printf("%s: largest deviation from the published total/heading/inclination %.3g deg\n", filter.c_str(), worst);
}

/// Ours against the score of a reference library's outputs, per trial; returns our mean total.
double check_reference_scores(const std::string& filter, const ParamSet& ps, const std::string& ref_dir, const std::string& var,
                              double tol_deg) {
  auto ds = datasets::make_dataset("broad");
  double worst = 0.0, sum = 0.0, ref_sum = 0.0;
  int n = 0;
  for (const auto& id : ds->recordings()) {
    const auto rec = ds->load(id);
    const OrientationRmse r = run_broad(filter, ps, rec);
    const OrientationRmse ref = score(test::reference_quats(ref_dir, id, var), rec);
    print(filter.c_str(), id, r, ref);
    EXPECT_LT(largest_difference(r, ref), tol_deg) << filter << " " << id;
    worst = std::max(worst, largest_difference(r, ref));
    sum += r.total_deg, ref_sum += ref.total_deg, ++n;
  }
  EXPECT_EQ(n, 9);
  std::printf("%s: mean total %.4f deg (reference %.4f), largest per-trial deviation %.3g deg\n", filter.c_str(), sum / n, ref_sum / n,
              worst);
  return sum / n;
}

const ParamSet kMadgwickBroad{
    {"beta", 0.12}, {"mag_ref", std::string("xio2011")}, {"precision", std::string("float32")}, {"init", std::string("broad_example")}};
}  // namespace

TEST(BroadData, MadgwickXio2011Float32ReproducesPublishedPerTrialWithin0p01Deg) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_madgwick_average_rmse.json");
  check_published("madgwick", kMadgwickBroad, "results_madgwick_average_rmse.json", 0.01);
}

// The published Mahony numbers carry the example code's start: its integral term keeps the bias it
// winds up while converging from there, so from the first-sample TRIAD instead trials differ by up
// to 0.38 deg (the next test).
TEST(BroadData, MahonyFloat32ReproducesPublishedPerTrialWithin0p01Deg) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_mahony_average_rmse.json");
  check_published("mahony", {{"kp", 0.74}, {"ki", 0.0012}, {"precision", std::string("float32")}, {"init", std::string("broad_example")}},
                  "results_mahony_average_rmse.json", 0.01);
}

TEST(BroadData, MahonyFromTheTriadStartDiffersFromThePublishedByMoreThan0p1Deg) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_mahony_average_rmse.json");
  const auto ref = reference("results_mahony_average_rmse.json");
  auto ds = datasets::make_dataset("broad");
  double worst = 0.0;
  for (const auto& id : ds->recordings()) {
    const OrientationRmse r = run_broad("mahony", {{"kp", 0.74}, {"ki", 0.0012}, {"precision", std::string("float32")}}, ds->load(id));
    const double pub = ref.at("trials").at(id).at("tagp_parameters").at("total_rmse_deg").get<double>();
    worst = std::max(worst, std::abs(r.total_deg - pub));
  }
  std::printf("mahony init=triad: largest per-trial total deviation from the published %.3f deg\n", worst);
  EXPECT_GT(worst, 0.1);  // the start matters (else init = broad_example would be needless)
}

TEST(BroadData, MadgwickDoubleWithin0p1DegOfPublished) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_madgwick_average_rmse.json");
  ParamSet ps = kMadgwickBroad;
  ps.erase("precision");
  check_published("madgwick", ps, "results_madgwick_average_rmse.json", 0.1);
}

TEST(BroadData, VqfDefaultsScoresAsTheAuthorsLibraryPerTrialWithin0p001Deg) {
  IMUBENCH_REQUIRE_REFERENCE("vqf");
  const double mean = check_reference_scores("vqf", {}, "vqf", "quat9d", 0.001);
  EXPECT_NEAR(mean, 2.800, 0.0005);  // the reference README's mean total
}

// form = early_rejection is kept beside the authors' form because it scores better on BROAD.
TEST(BroadData, VqfEarlyRejectionFormScoresBelowTheAuthorsForm) {
  IMUBENCH_REQUIRE_DATA("broad");
  auto ds = datasets::make_dataset("broad");
  double authors = 0.0, early = 0.0;
  for (const auto& id : ds->recordings()) {
    const auto rec = ds->load(id);
    const OrientationRmse a = run_broad("vqf", {}, rec), e = run_broad("vqf", {{"form", std::string("early_rejection")}}, rec);
    std::printf("vqf %s authors total %.4f heading %.4f incl %.4f | early_rejection total %.4f heading %.4f incl %.4f\n", id.c_str(),
                a.total_deg, a.heading_deg, a.inclination_deg, e.total_deg, e.heading_deg, e.inclination_deg);
    authors += a.total_deg, early += e.total_deg;
  }
  std::printf("vqf mean total: authors %.4f, early_rejection %.4f\n", authors / 9, early / 9);
  EXPECT_LT(early, authors);
}

TEST(BroadData, FusionAhrsDefaultsScoresAsXioLibraryPerTrialWithin0p01Deg) {
  IMUBENCH_REQUIRE_REFERENCE("fusion");
  const double mean = check_reference_scores("fusion_ahrs", {}, "fusion", "quat", 0.01);
  EXPECT_NEAR(mean, 12.96, 0.005);  // the reference README's mean total
}
