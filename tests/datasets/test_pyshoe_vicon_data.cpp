// PyShoe VICON loader on the 28 real trials: shapes, 200 Hz, |acc| ≈ g at rest, the vicon_speed
// reference (docs/studies/detection.md#reference-statistics: rest fraction 20–55 %, mean 34 %; 87 %
// agreement with zv_shoe_opt), and the builder at G_vicon_opt against the stored zv_vicon_opt
// (reported).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdio>

#include "experiments/datasets/dataset.hpp"
#include "support/test_support.hpp"

namespace ds = imubench::datasets;

TEST(PyshoeViconData, ShapesReferenceRuleAndStoredLabels) {
  IMUBENCH_REQUIRE_DATA("pyshoe-vicon/2017-11-22-11-22-03.mat");
  const auto d = ds::make_dataset("pyshoe_vicon");
  const auto ids = d->recordings();
  ASSERT_EQ(ids.size(), 28u);
  double rest_sum = 0, shoe_sum = 0, vicon_opt_min = 1.0, vicon_opt_sum = 0;
  for (const auto& id : ids) {
    const auto r = d->load(id);
    const auto& s = r.series;
    ASSERT_TRUE(s.truth.has_value());
    ASSERT_EQ(s.acc_b.size(), s.size());
    ASSERT_EQ(s.gyr_b.size(), s.size());
    EXPECT_FALSE(s.has_mag);
    EXPECT_EQ(r.scalars.at("gravity_m_s2"), 9.8029);
    EXPECT_NEAR(static_cast<double>(s.size() - 1) / (s.t_s.back() - s.t_s.front()), 200.0, 1.0) << id;
    const auto& act = s.truth->active;
    const auto& zs = r.channels.at("zv_shoe_opt");
    const auto& zv = r.channels.at("zv_vicon_opt");
    const auto& v = r.channels.at("vicon_speed_m_s");
    const double gv = r.scalars.at("G_vicon_opt");
    std::size_t rest = 0, agree_shoe = 0, agree_vopt = 0;
    double acc_rest = 0;
    std::vector<double> rest_norms;
    for (std::size_t k = 0; k < s.size(); ++k) {
      rest += act[k] == 0;
      agree_shoe += (act[k] == 0) == (zs[k] != 0);
      agree_vopt += (v[k] < gv) == (zv[k] != 0);
      if (zs[k] != 0) rest_norms.push_back(s.acc_b[k].norm());  // pyshoe's SHOE says the foot is still
    }
    const double n = static_cast<double>(s.size());
    const double rest_frac = static_cast<double>(rest) / n, shoe = static_cast<double>(agree_shoe) / n,
                 vopt = static_cast<double>(agree_vopt) / n;
    std::nth_element(rest_norms.begin(), rest_norms.begin() + static_cast<long>(rest_norms.size() / 2), rest_norms.end());
    acc_rest = rest_norms[rest_norms.size() / 2];
    rest_sum += rest_frac, shoe_sum += shoe, vicon_opt_sum += vopt;
    vicon_opt_min = std::min(vicon_opt_min, vopt);
    std::printf("%s: N=%zu rest=%.3f agree(zv_shoe_opt)=%.3f builder@G_vicon_opt=%.5f vs zv_vicon_opt (G=%.4g) median|acc|@zv_shoe=%.3f best=%s\n",
                id.c_str(), s.size(), rest_frac, shoe, vopt, gv, acc_rest, r.attributes.at("best_detector").c_str());
    EXPECT_GE(rest_frac, 0.20 - 0.01) << id;
    EXPECT_LE(rest_frac, 0.55 + 0.01) << id;
    EXPECT_NEAR(acc_rest, 9.8029, 0.1) << id;
    // The stored per-detector errors: the best detector's entry is the best error.
    EXPECT_NEAR(r.scalars.at("trial_error_" + r.attributes.at("best_detector")), r.scalars.at("best_error"), 1e-12) << id;
  }
  const double m = static_cast<double>(ids.size());
  std::printf("mean rest fraction %.4f, mean agreement with zv_shoe_opt %.4f, builder vs zv_vicon_opt mean %.5f min %.5f\n",
              rest_sum / m, shoe_sum / m, vicon_opt_sum / m, vicon_opt_min);
  EXPECT_NEAR(rest_sum / m, 0.34, 0.01 + 0.005);
  EXPECT_NEAR(shoe_sum / m, 0.87, 0.01 + 0.005);
  EXPECT_GE(vicon_opt_min, 0.999);  // 100 % expected (see the header)
}
