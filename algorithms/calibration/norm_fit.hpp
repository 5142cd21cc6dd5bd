// Nonlinear least squares of the norm methods (docs/studies/calibration.md#solvers): the correction
// u = C(p)(y - b) in one of the published parameterisations of C, the residuals
//   J1: r = ref - ‖h‖,  J2: r = ref² - ‖h‖² (+ tr(CΣCᵀ)/n, Frosio's noise-bias term),  h = C(y - b),
// with analytic Jacobians chained through dC/dp (dual numbers for the parameterisation only, once
// per evaluation, so the cost stays linear in the sample count), solved by Ceres LM (normal equations) or
// NLopt (subplex / bobyqa) as a derivative-free cross-check, plus the post-checks and the common
// algebraic start (ligriffiths2004) every iterative method uses.
#pragma once

#include <string>
#include <vector>

#include "algorithms/core/calibrator.hpp"

namespace imubench::calib {

/// Parameterisations of C (names of the methods that use them).
enum class CForm {
  full,       ///< 9 entries
  lower,      ///< lower-triangular, 6 (gebre2006)
  upper,      ///< upper-triangular, 6 (vasconcelos2011 start)
  symmetric,  ///< symmetric, 6 (twostep2002, frosio2009)
  inv_diag,   ///< diag(1/s), p = s (lotters1998)
  skog,       ///< (S·T(alpha, beta, gamma))^-1, p = [s, alpha, beta, gamma] (skog2006)
  camps,      ///< T·K^-1, T lower unit-diagonal, p = [k, t10, t20, t21] (camps2009)
  fong,       ///< U·diag(k), U upper unit-diagonal, p = [k, u01, u02, u12] (fong2008, imu_tk)
  olivares,   ///< [[1/sx, sxy, sxz], [sxy, 1/sy, syz], [sxz, syz, 1/sz]] (camps2009 olivares2015)
};
int form_size(CForm f);
const char* form_name(CForm f);
/// C(p).
Mat3 form_matrix(CForm f, const double* p);
/// The parameters whose C(p) has C(p)ᵀC(p) = G (equal up to a rotation): the common start's
/// conversion (triangular: Cholesky, diagonal: sqrt diag, symmetric: square root).
std::vector<double> form_from_gram(CForm f, const Mat3& G);

enum class NormCost { j1, j2 };

struct NormData {
  std::vector<Vec3> y;
  double ref = 1.0;
  /// Frosio's correction: per-point covariance / count (empty: off).
  std::vector<Mat3> cov_over_n;
};

/// Residuals and (optionally) the analytic Jacobian [dr/dp, dr/db] (N x (n_p + 3)).
void norm_residuals(const NormData& d, CForm f, NormCost c, const double* p, const Vec3& b, Eigen::VectorXd& r,
                    Eigen::MatrixXd* J);

/// The nonlinear solver of a norm fit: Ceres LM, or an NLopt derivative-free cross-check.
enum class NormSolver { lm, subplex, bobyqa };

struct NormFitOptions {
  CForm form = CForm::symmetric;
  NormCost cost = NormCost::j1;
  NormSolver solver = NormSolver::lm;
  int max_iterations = 200;
  bool fix_c = false;  ///< bias only (twostep2002 bias_only)
};

struct NormFit {
  Mat3 C = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  std::vector<double> p;
  Status status;
  int iterations = 0;
  double cost = 0.0;
  double jac_ratio = 0.0;  ///< sigma_min / sigma_max of the column-normalised Jacobian
  std::string start;       ///< which start was used (logged)
};

/// Solves from (C0, b0) (converted to the form through C0ᵀC0) and runs the post-checks: finite,
/// det C > 0, s_i > 0, cond(C) < 1e4 (else failed{ill_conditioned}); Jacobian ratio <= 1e-10 ->
/// warning{ill_conditioned}; no convergence -> failed{no_convergence}.
NormFit norm_fit(const NormData& d, const Mat3& C0, const Vec3& b0, const NormFitOptions& o);

/// The common initial guess (docs/studies/calibration.md#common-initial-guess): ligriffiths2004
/// scaled to ref; if non-PD the axis-pair start when the six Ferraris labels exist, else centroid +
/// isotropic scale.
struct Start {
  Mat3 C = Mat3::Identity();
  Vec3 b = Vec3::Zero();
  std::string which;
};
Start common_start(const std::vector<Vec3>& y, const CalibSession& s, double ref);

}  // namespace imubench::calib
