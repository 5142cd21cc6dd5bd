// Cross-check on the PyShoe VICON trials (docs/studies/detection.md#tests, PyShoe cross-check): at
// pyshoe's stored per-trial thresholds G_*_opt, the SI block-window forms reproduce pyshoe's stored
// zero-velocity labels zv_*_opt, and the default centred sliding windows agree with them to the
// stated levels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "algorithms/registry.hpp"
#include "experiments/datasets/dataset.hpp"
#include "tests/support/test_support.hpp"

namespace imubench {
namespace {

const std::vector<datasets::Recording>& trials() {
  static const std::vector<datasets::Recording> all = [] {
    std::vector<datasets::Recording> v;
    const auto ds = datasets::make_dataset("pyshoe_vicon");
    for (const auto& id : ds->recordings()) v.push_back(ds->load(id));
    return v;
  }();
  return all;
}

// pyshoe's detector configuration (docs/studies/detection.md#tests, PyShoe cross-check).
ParamSet pyshoe_params(const std::string& det, const std::string& align) {
  const double sigma_a = 0.00098, sigma_w = 8.7266463e-5;
  ParamSet p{{"units", std::string("si")}, {"window", std::int64_t{5}}, {"align", align}};
  if (det == "shod") {
    p["var_acc"] = sigma_a * sigma_a;
    p["var_gyr"] = sigma_w * sigma_w;
    p["gravity_m_s2"] = 9.8029;
  } else if (det == "amvd") {
    p["var_acc"] = 1.0;
  } else if (det == "ared") {
    p["var_gyr"] = 1.0;
  } else if (det == "mbgtd") {
    p["norm"] = std::string("pyshoe");
    p["space"] = std::string("vec3");
  }
  return p;
}

// Fraction of samples where (score < G) equals the stored zero-velocity label.
double agreement(const datasets::Recording& r, const std::string& det, const std::string& pyshoe_name,
                 const std::string& align) {
  const auto& zv = r.channels.at("zv_" + pyshoe_name + "_opt");
  const double g = r.scalars.at("G_" + pyshoe_name + "_opt");
  const auto score = make_detector(det, pyshoe_params(det, align))->score(r.series);
  std::size_t same = 0;
  for (std::size_t k = 0; k < score.size(); ++k) same += (score[k] < g) == (zv[k] != 0.0);
  return static_cast<double>(same) / static_cast<double>(score.size());
}

struct Check {
  const char* det;
  const char* pyshoe;
};
const Check kChecks[] = {{"shod", "shoe"}, {"ared", "ared"}, {"amvd", "amvd"}, {"mbgtd", "mbgtd"}};

TEST(PyshoeData, BlockFormsReproduceStoredLabelsOn100Percent) {
  IMUBENCH_REQUIRE_DATA("pyshoe-vicon");
  ASSERT_EQ(trials().size(), 28u);
  for (const auto& c : kChecks) {
    double worst = 1.0;
    for (const auto& r : trials()) {
      // mbgtd: pyshoe writes each buffer into its start sample ("authors" for norm = pyshoe).
      const double a = agreement(r, c.det, c.pyshoe, std::string(c.det) == "mbgtd" ? "authors" : "block");
      worst = std::min(worst, a);
      EXPECT_EQ(a, 1.0) << c.det << " " << r.id;
    }
    std::printf("[pyshoe block] %-5s worst-trial agreement %.6f\n", c.det, worst);
  }
}

TEST(PyshoeData, CentredSlidingWindowsAgreeWithStoredLabels) {
  IMUBENCH_REQUIRE_DATA("pyshoe-vicon");
  struct Bound {
    const char* det;
    const char* pyshoe;
    double every, mean;
  };
  const Bound bounds[] = {{"shod", "shoe", 0.975, 0.985}, {"ared", "ared", 0.97, 0.98}, {"amvd", "amvd", 0.925, 0.95}};
  for (const auto& b : bounds) {
    double sum = 0, lo = 1, hi = 0;
    for (const auto& r : trials()) {
      const double a = agreement(r, b.det, b.pyshoe, "centre");
      EXPECT_GE(a, b.every) << b.det << " " << r.id;
      sum += a;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    const double mean = sum / static_cast<double>(trials().size());
    std::printf("[pyshoe centre] %-5s agreement %.4f-%.4f, mean %.4f\n", b.det, lo, hi, mean);
    EXPECT_GE(mean, b.mean) << b.det;
  }
}

}  // namespace
}  // namespace imubench
