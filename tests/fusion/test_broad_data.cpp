// BROAD regression (spec-orientation §8.3, §8.9): madgwick and mahony in the compatibility mode
// reproduce the published per-trial errors; vqf at defaults meets its reference (when registered).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "algorithms/core/orientation_metrics.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/madgwick.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/dataset.hpp"
#include "support/test_support.hpp"

using namespace imubench;

namespace {
// The initial state BROAD's example code (process_data.py, quatFromAccMag) writes into the C filters'
// native (NWU-type) quaternion: columns x = (z × −m) × z, y = z × x, z = a of a matrix taken as the
// body-to-earth rotation. That matrix holds the earth axes in body coordinates, i.e. it is the
// transpose of the attitude, so the start is off by 4-13 deg on these trials (not the true attitude).
// Madgwick forgets it within seconds; Mahony's integral term (Ki = 0.0012, time constant Kp/Ki ≈ 600 s)
// keeps the bias it winds up while converging, so the published Mahony numbers depend on it.
Quat broad_example_initial_enu(const Vec3& a, const Vec3& m) {
  const Vec3 z = a, x = z.cross(-m).cross(z), y = z.cross(x);
  Mat3 R;
  R.col(0) = x.normalized(), R.col(1) = y.normalized(), R.col(2) = z.normalized();
  return nwu_to_enu(Quat(R).normalized());  // the filters take ENU and apply q_z(−90°) ⊗ themselves
}

enum class Init { triad, broad_example };

// The BROAD protocol (spec §6.2): raw data, 9D; q0 from the first acc/mag sample, either the ENU
// TRIAD (our studies) or the example code's start (needed to reproduce the published numbers).
OrientationRmse run_broad(const std::string& filter, const ParamSet& ps, const datasets::Recording& rec,
                          Init init = Init::triad) {
  auto f = make_filter(filter, ps);
  const ImuSeries& s = rec.series;
  f->prepare(s);
  const Quat q0 = init == Init::broad_example ? broad_example_initial_enu(s.acc_b[0], s.mag_b[0])
                                              : quat_from_acc_mag(s.acc_b[0], s.has_mag ? &s.mag_b[0] : nullptr);
  f->reset(s.fs_hz, &q0);
  std::vector<Quat> q(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    f->update(s.gyr_b[k], s.acc_b[k], (f->uses_mag() && s.has_mag) ? &s.mag_b[k] : nullptr, s.dt(k));
    q[k] = f->q_eb();
  }
  return broad_rmse(q, s.truth->q_eb, s.truth->active, false);
}

nlohmann::json reference(const std::string& file) {
  std::ifstream in(test::data_root() / "broad/reference" / file);
  return nlohmann::json::parse(in);
}

void check_regression(const std::string& filter, const ParamSet& ps, const std::string& ref_file, double tol_deg,
                      Init init = Init::broad_example) {
  const auto ref = reference(ref_file);
  auto ds = datasets::make_dataset("broad");
  int n = 0;
  double worst = 0.0;
  for (const auto& id : ds->recordings()) {
    const auto rec = ds->load(id);
    const auto& tr = ref.at("trials").at(id).at("tagp_parameters");
    const OrientationRmse r = run_broad(filter, ps, rec, init);
    EXPECT_NEAR(r.total_deg, tr.at("total_rmse_deg").get<double>(), tol_deg) << filter << " " << id << " total";
    EXPECT_NEAR(r.heading_deg, tr.at("heading_rmse_deg").get<double>(), tol_deg) << filter << " " << id << " heading";
    EXPECT_NEAR(r.inclination_deg, tr.at("inclination_rmse_deg").get<double>(), tol_deg) << filter << " " << id << " incl";
    for (const char* k : {"total_rmse_deg", "heading_rmse_deg", "inclination_rmse_deg"}) {
      const double ours = std::string(k) == "total_rmse_deg" ? r.total_deg : std::string(k) == "heading_rmse_deg" ? r.heading_deg : r.inclination_deg;
      worst = std::max(worst, std::abs(ours - tr.at(k).get<double>()));
    }
    std::printf("%s %s total %.6f (published %.6f) heading %.6f incl %.6f\n", filter.c_str(), id.c_str(), r.total_deg,
                tr.at("total_rmse_deg").get<double>(), r.heading_deg, r.inclination_deg);
    ++n;
  }
  EXPECT_EQ(n, 9);
  std::printf("%s: largest deviation from the published total/heading/inclination %.3g deg\n", filter.c_str(), worst);
}
}  // namespace

TEST(BroadData, MadgwickXio2011Float32ReproducesPublishedTotalsWithin0p01Deg) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_madgwick_average_rmse.json");
  check_regression("madgwick",
                   {{"beta", 0.12}, {"mag_ref", std::string("xio2011")}, {"precision", std::string("float32")}},
                   "results_madgwick_average_rmse.json", 0.01);
}

// The published Mahony numbers carry the example code's initial state (see broad_example_initial_enu):
// with the true first-sample attitude instead, trials differ by up to 0.35 deg (measured).
TEST(BroadData, MahonyFloat32ReproducesPublishedTotalsWithin0p01Deg) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_mahony_average_rmse.json");
  check_regression("mahony", {{"kp", 0.74}, {"ki", 0.0012}, {"precision", std::string("float32")}},
                   "results_mahony_average_rmse.json", 0.01);
}

TEST(BroadData, MadgwickDoubleWithin0p1DegOfPublished) {
  IMUBENCH_REQUIRE_DATA("broad/reference/results_madgwick_average_rmse.json");
  check_regression("madgwick", {{"beta", 0.12}, {"mag_ref", std::string("xio2011")}},
                   "results_madgwick_average_rmse.json", 0.1);
}

TEST(BroadData, VqfDefaultsMeanTotalAtMost3p08Deg) {
  IMUBENCH_REQUIRE_DATA("broad");
  if (find_algorithm("vqf") == nullptr) GTEST_SKIP() << "vqf not registered yet";
  auto ds = datasets::make_dataset("broad");
  double sum = 0.0;
  int n = 0;
  for (const auto& id : ds->recordings()) {
    const OrientationRmse r = run_broad("vqf", {}, ds->load(id));
    std::printf("vqf %s total %.4f heading %.4f incl %.4f\n", id.c_str(), r.total_deg, r.heading_deg, r.inclination_deg);
    sum += r.total_deg, ++n;
  }
  EXPECT_LE(sum / n, 3.08);
}
