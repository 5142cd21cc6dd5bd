// Analytic Jacobians of the norm residuals J1 / J2 (and Frosio's term) in every parameterisation
// against central differences (docs/studies/calibration.md#tests, item 5).
#include <gtest/gtest.h>

#include "algorithms/calibration/norm_fit.hpp"
#include "algorithms/calibration/quadric.hpp"
#include "calibration/calib_test_util.hpp"

namespace imubench {
namespace {

using calib::CForm;
using calib::NormCost;

TEST(NormJacobian, AnalyticMatchesCentralDifferencesTo1e6EveryForm) {
  const SensorModel truth = test::random_model(3);
  calib::NormData d;
  d.ref = kStandardGravity;
  for (const auto& u : test::uniform_directions(30, 4)) d.y.push_back(truth.apply(d.ref * u) + Vec3(0.05, -0.02, 0.03));
  const Mat3 C0 = truth.A.inverse() * 1.01;
  const CForm forms[] = {CForm::full, CForm::lower, CForm::upper, CForm::symmetric, CForm::inv_diag,
                         CForm::skog, CForm::camps, CForm::fong, CForm::olivares};
  for (const CForm f : forms)
    for (int variant = 0; variant < 3; ++variant) {
      const NormCost c = variant == 0 ? NormCost::j1 : NormCost::j2;
      calib::NormData dd = d;
      if (variant == 2)
        for (std::size_t k = 0; k < d.y.size(); ++k) dd.cov_over_n.push_back(Mat3::Identity() * 1e-3 * (1.0 + 0.1 * k));
      std::vector<double> p = calib::form_from_gram(f, C0.transpose() * C0);
      Vec3 b = truth.b;
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      calib::norm_residuals(dd, f, c, p.data(), b, r, &J);
      const int np = calib::form_size(f);
      for (int k = 0; k < np + 3; ++k) {
        const double x0 = k < np ? p[static_cast<std::size_t>(k)] : b(k - np);
        const double h = 1e-6 * std::max(1e-3, std::abs(x0));
        Eigen::VectorXd rp, rm;
        auto set = [&](double v) {
          if (k < np) p[static_cast<std::size_t>(k)] = v;
          else b(k - np) = v;
        };
        set(x0 + h);
        calib::norm_residuals(dd, f, c, p.data(), b, rp, nullptr);
        set(x0 - h);
        calib::norm_residuals(dd, f, c, p.data(), b, rm, nullptr);
        set(x0);
        const Eigen::VectorXd num = (rp - rm) / (2 * h);
        const double scale = std::max(1.0, J.col(k).norm());
        EXPECT_LT((num - J.col(k)).norm() / scale, 1e-6)
            << calib::form_name(f) << " cost " << variant << " parameter " << k;
      }
    }
}

TEST(NormForms, GramConversionReproducesTheGramTo1e12) {
  const Mat3 C0 = test::random_model(6).A.inverse();
  const Mat3 G = C0.transpose() * C0;
  const CForm forms[] = {CForm::full, CForm::lower, CForm::upper, CForm::symmetric, CForm::inv_diag,
                         CForm::skog, CForm::camps, CForm::fong, CForm::olivares};
  for (const CForm f : forms) {
    if (f == CForm::inv_diag) continue;  // diagonal: only diag(G) is representable
    const std::vector<double> p = calib::form_from_gram(f, G);
    const Mat3 C = calib::form_matrix(f, p.data());
    EXPECT_LT((C.transpose() * C - G).norm() / G.norm(), 1e-12) << calib::form_name(f);
  }
}

}  // namespace
}  // namespace imubench
