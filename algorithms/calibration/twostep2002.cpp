#include "algorithms/calibration/twostep2002.hpp"

#include <Eigen/QR>
#include <Eigen/Eigenvalues>
#include <Eigen/Cholesky>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Twostep2002::Params>& Twostep2002::param_table() {
  static const ParamTable<Params> t{IMUBENCH_NORM_COMMON_FIELDS(Params),
        choice<Params>("variant", &Params::variant, {"full", "bias_only"}, "D symmetric + b, or b only")};
  return t;
}

CalibResult Twostep2002::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "twostep2002", false, 10, pr, fail)) return fail;
  const bool bias_only = p_.variant == "bias_only";
  // Step 1 (centred, linear): z = ‖y‖² - ref² = -yᵀE y + 2yᵀe + const; the means remove const.
  const auto n = static_cast<Eigen::Index>(pr.y.size());
  const int nu = bias_only ? 3 : 9;
  Eigen::MatrixXd A(n, nu);
  Eigen::VectorXd z(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vec3& y = pr.y[static_cast<std::size_t>(k)];
    z(k) = y.squaredNorm() - pr.ref * pr.ref;
    if (bias_only) A.row(k) << 2 * y.x(), 2 * y.y(), 2 * y.z();
    else
      A.row(k) << -y.x() * y.x(), -y.y() * y.y(), -y.z() * y.z(), -2 * y.y() * y.z(), -2 * y.x() * y.z(),
          -2 * y.x() * y.y(), 2 * y.x(), 2 * y.y(), 2 * y.z();
  }
  z.array() -= z.mean();
  for (int j = 0; j < nu; ++j) A.col(j).array() -= A.col(j).mean();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  // On noise-free data the full step 1 is rank-deficient by construction: the points satisfy their
  // own quadric, a combination of the centred regressors that is constant (the scale information
  // sits in the discarded constant). Then step 2 starts from the common algebraic start instead.
  const bool step1_ok = qr.rank() == nu;
  if (!step1_ok && bias_only) return calib::failed("degenerate_geometry", "twostep2002: the centred design is rank-deficient");
  const Eigen::VectorXd w = step1_ok ? Eigen::VectorXd(qr.solve(z)) : Eigen::VectorXd::Zero(nu);
  calib::Start st;
  st.which = "twostep step 1";
  if (!step1_ok) {
    st = calib::common_start(pr.y, s, pr.ref);
    st.which += " (twostep step 1 rank-deficient)";
  } else if (bias_only) {
    st.C = Mat3::Identity();
    st.b = w;
  } else {
    Mat3 IE;
    IE << 1 + w(0), w(5), w(4), w(5), 1 + w(1), w(3), w(4), w(3), 1 + w(2);
    Eigen::SelfAdjointEigenSolver<Mat3> es(IE);
    if (!(es.eigenvalues().minCoeff() > 0.0))
      return calib::failed("non_pd_quadric", "twostep2002: I + E is not positive definite (poor coverage?)");
    st.C = calib::sym_sqrt(IE);
    st.b = IE.ldlt().solve(Vec3(w(6), w(7), w(8)));
  }
  // Step 2: LM on J2 (u = (I + D)(y - b), the symmetric form).
  calib::MethodFit f;
  if (bias_only) {
    calib::NormData d{pr.y, pr.ref, {}};
    calib::NormFitOptions o;
    o.cost = calib::NormCost::j2;
    o.solver = p_.solver;
    o.fix_c = true;
    const calib::NormFit nf = calib::norm_fit(d, st.C, st.b, o);
    f.C = nf.C;
    f.b = nf.b;
    f.status = nf.status;
    f.iterations = nf.iterations;
    f.cost = nf.cost;
    f.start = st.which;
  } else {
    f = calib::iterative_fit(pr, s, p_, calib::CForm::symmetric, calib::NormCost::j2, {}, &st);
  }
  CalibResult r = calib::finish_norm(pr, s, f, "twostep2002");
  if (bias_only && r.model.valid) r.model.identified = {false, false, false, false, false, false, false, false, false, true, true, true};
  return r;
}

}  // namespace imubench
