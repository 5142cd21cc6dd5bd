#include "algorithms/calibration/renaudin2010.hpp"

#include <Eigen/Eigenvalues>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

namespace {

// Hermite-corrected power t_e(x) (E t_e(x + noise) = x^e for noise ~ N(0, s2)).
double tpow(double x, int e, double s2) {
  switch (e) {
    case 0: return 1.0;
    case 1: return x;
    case 2: return x * x - s2;
    case 3: return x * x * x - 3.0 * s2 * x;
    default: return x * x * x * x - 6.0 * s2 * x * x + 3.0 * s2 * s2;
  }
}

}  // namespace

const ParamTable<Renaudin2010::Params>& Renaudin2010::param_table() {
  static const ParamTable<Params> t{IMUBENCH_NORM_COMMON_FIELDS(Params),
        real<Params>("noise_var", &Params::noise_var, -1.0, 1e12, "raw^2", "noise variance; < 0 = from the static poses")};
  return t;
}

CalibResult Renaudin2010::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "renaudin2010", false, 11, pr, fail)) return fail;
  double var = p_.noise_var;
  if (var < 0.0) {  // from the static poses
    var = 0.0;
    double n = 0.0;
    for (const auto& ps : s.poses) {
      if (ps.end <= ps.begin + 1) continue;
      const Mat3 c = calib::pose_cov(s.y, ps);
      var += c.trace() / 3.0 / (pr.pose_means ? static_cast<double>(calib::pose_count(ps)) : 1.0);
      n += 1.0;
    }
    var = n > 0.0 ? var / n : 0.0;
  }
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  const double s2 = var / (nz.scale * nz.scale);
  // Exponents (x, y, z) and coefficient of each design column.
  static const int ex[10][3] = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
  static const double co[10] = {1, 1, 1, 2, 2, 2, 2, 2, 2, 1};
  Eigen::Matrix<double, 10, 10> Psi = Eigen::Matrix<double, 10, 10>::Zero();
  for (const auto& raw : pr.y) {
    const Vec3 x = nz.apply(raw);
    double t[3][5];
    for (int a = 0; a < 3; ++a)
      for (int e = 0; e <= 4; ++e) t[a][e] = tpow(x(a), e, s2);
    for (int i = 0; i < 10; ++i)
      for (int j = i; j < 10; ++j)
        Psi(i, j) += co[i] * co[j] * t[0][ex[i][0] + ex[j][0]] * t[1][ex[i][1] + ex[j][1]] * t[2][ex[i][2] + ex[j][2]];
  }
  Psi.triangularView<Eigen::StrictlyLower>() = Psi.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 10, 10>> es(Psi);
  const calib::Vec10 v = es.eigenvectors().col(0);
  const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::upper_cholesky);
  calib::MethodFit f;
  f.C = e.C;
  f.b = e.b;
  f.status = e.status;
  return calib::finish_norm(pr, s, f, "renaudin2010");
}

}  // namespace imubench
