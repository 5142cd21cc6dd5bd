#include "algorithms/calibration/dorveaux2009.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Dorveaux2009::Params>& Dorveaux2009::param_table() {
  static const ParamTable<Params> t{IMUBENCH_NORM_COMMON_FIELDS(Params),
        integer<Params, int>("max_iterations", &Params::max_iterations, 1, 100000, "", "fixed-point iterations"),
        real<Params>("tolerance", &Params::tolerance, 0.0, 1.0, "", "stop tolerance")};
  return t;
}

CalibResult Dorveaux2009::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "dorveaux2009", false, 12, pr, fail)) return fail;
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  std::vector<Vec3> x(pr.y.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = nz.apply(pr.y[k]);
  Mat3 Atot = Mat3::Identity();
  Vec3 ctot = Vec3::Zero();
  const auto n = static_cast<Eigen::Index>(x.size());
  int it = 0;
  bool converged = false;
  std::vector<double> steps;  // ‖A_k - I‖_F + ‖c_k‖ per iteration (the contraction rate when it stalls)
  for (; it < p_.max_iterations && !converged; ++it) {
    // min Σ‖A x_n + c - x_n/‖x_n‖‖²: one 4-column LS shared by the three output rows.
    Eigen::MatrixXd M(n, 4);
    Eigen::MatrixXd T(n, 3);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Vec3& v = x[static_cast<std::size_t>(k)];
      M.row(k) << v.x(), v.y(), v.z(), 1.0;
      T.row(k) = (v / v.norm()).transpose();
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
    if (qr.rank() < 4) return calib::failed("degenerate_geometry", "dorveaux2009: the affine design is rank-deficient");
    const Eigen::Matrix<double, 4, 3> W = qr.solve(T);
    const Mat3 Ak = W.topRows<3>().transpose();
    const Vec3 ck = W.row(3).transpose();
    for (auto& v : x) v = Ak * v + ck;
    Atot = Ak * Atot;
    ctot = Ak * ctot + ck;
    steps.push_back((Ak - Mat3::Identity()).norm() + ck.norm());
    converged = steps.back() < p_.tolerance;
  }
  calib::MethodFit f;
  f.iterations = it;
  if (!converged) {
    // Why it stalls: the step shrinks linearly at rate rho; on six positions (placement error
    // 0.5 deg) rho = 1 - 1e-4, because the cross-axis terms the iteration still moves are fixed
    // only by the placement error (six directions determine 6 of the 9 parameters).
    std::string why;
    const std::size_t m = std::min<std::size_t>(50, steps.size() - 1);
    if (m > 0 && steps[steps.size() - 1 - m] > 0.0) {
      const double rho = std::pow(steps.back() / steps[steps.size() - 1 - m], 1.0 / static_cast<double>(m));
      why = fmt::format(": step {:.3g} shrinking by {:.6f} per iteration", steps.back(), rho);
      if (rho < 1.0 && steps.back() > p_.tolerance)
        why += fmt::format(" (~{:.2g} more iterations)", std::log(p_.tolerance / steps.back()) / std::log(rho));
    }
    if (pr.directions < 9)
      why += fmt::format("; points in {} distinct directions: the fixed point is not determined by the geometry", pr.directions);
    f.status = Status::failed("no_convergence", "no fixed point within " + std::to_string(p_.max_iterations) + " iterations" + why);
    return calib::finish_norm(pr, s, f, "dorveaux2009");
  }
  // u = ref·(Atot (y - m)/s + ctot) = C (y - b).
  f.C = pr.ref * Atot / nz.scale;
  f.b = nz.centre - nz.scale * Atot.inverse() * ctot;
  f.status = Status::ok_status();
  return calib::finish_norm(pr, s, f, "dorveaux2009");
}

}  // namespace imubench
