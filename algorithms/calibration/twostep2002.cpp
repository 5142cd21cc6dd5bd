#include "algorithms/calibration/twostep2002.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Twostep2002::Params>& Twostep2002::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_NORM_COMMON_FIELDS(Params),
      choice<Params>("variant", &Params::variant, {{"full", Params::Variant::full}, {"bias_only", Params::Variant::bias_only}},
                     "D symmetric + b, or b only")};
  return t;
}

CalibResult Twostep2002::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "twostep2002", false, 10, pr, fail)) return fail;
  calib::Start st;
  if (p_.variant == Params::Variant::bias_only) {
    // Step 1 (centred, linear): z = ‖y‖² - ref² = 2yᵀb + const with D = 0; the means remove const.
    const auto n = static_cast<Eigen::Index>(pr.y.size());
    Eigen::MatrixXd A(n, 3);
    Eigen::VectorXd z(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Vec3& y = pr.y[static_cast<std::size_t>(k)];
      z(k) = y.squaredNorm() - pr.ref * pr.ref;
      A.row(k) = 2.0 * y.transpose();
    }
    z.array() -= z.mean();
    for (int j = 0; j < 3; ++j) A.col(j).array() -= A.col(j).mean();
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < 3) return calib::failed("degenerate_geometry", "twostep2002: the centred design is rank-deficient");
    st.C = Mat3::Identity();
    st.b = qr.solve(z);
    st.which = "twostep step 1 (bias only)";
    calib::NormData d{pr.y, pr.ref, {}};
    calib::NormFitOptions o;
    o.cost = calib::NormCost::j2;
    o.solver = p_.solver;
    o.fix_c = true;
    const calib::NormFit nf = calib::norm_fit(d, st.C, st.b, o);
    calib::MethodFit f;
    f.C = nf.C;
    f.b = nf.b;
    f.status = nf.status;
    f.iterations = nf.iterations;
    f.cost = nf.cost;
    f.start = st.which;
    CalibResult r = calib::finish_norm(pr, s, f, "twostep2002", 3);
    if (r.model.valid) r.model.identified = {false, false, false, false, false, false, false, false, false, true, true, true};
    return r;
  }
  // Step 1, full form. The paper's regression z = ‖y‖² - ref² = -yᵀE y + 2yᵀe + const cannot be
  // used as printed when the reference norm is constant (a calibration session, not an orbit):
  // after centring, E = -I, e = 0 fits every data set exactly (‖y‖² minus its mean is the centred
  // ‖y‖² regressor), so the solution is that trivial point plus a free multiple of the true quadric
  // and LS lands near I + E ≈ 0 (the non_pd_quadric of every earlier run). With P = I + E the
  // centred equation yᵀP y - 2yᵀe = const is homogeneous in (P, e): its direction is the smallest
  // right singular vector of the centred design, and the constant (mean of the uncentred quadric)
  // then fixes the scale so that the mean of (y - b)ᵀ(I + E)(y - b) is ref² (RECONSTRUCTION).
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  // QR of [1 | D9] (the ones column first): its trailing 9 x 9 block is the R of the centred D9,
  // its first row the column sums / sqrt(N), so the means come for free.
  const Eigen::MatrixXd R1 = calib::streamed_r(pr.y.size(), 10, [&](std::size_t k, double* o) {
    double d[10];
    calib::quadric_row(nz.apply(pr.y[k]), d);
    o[0] = 1.0;
    for (int j = 0; j < 9; ++j) o[j + 1] = d[j];
  });
  const Eigen::Matrix<double, 9, 9> R = R1.bottomRightCorner(9, 9);
  const Eigen::Matrix<double, 9, 1> mean9 = R1.row(0).tail(9).transpose() / R1(0, 0);
  Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(R, Eigen::ComputeFullV);
  calib::Vec10 v;
  v.head<9>() = svd.matrixV().col(8);
  v(9) = -mean9.dot(v.head<9>());
  const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::symmetric);
  if (e.status.is_failed())
    return calib::failed("non_pd_quadric", "twostep2002: step 1 gives I + E not positive definite (poor coverage?)");
  st.C = e.C;
  st.b = e.b;
  st.which = "twostep step 1 (centred)";
  // Step 2: LM on J2 (u = (I + D)(y - b), the symmetric form).
  const calib::MethodFit f = calib::iterative_fit(pr, s, p_, calib::CForm::symmetric, calib::NormCost::j2, {}, &st);
  return calib::finish_norm(pr, s, f, "twostep2002");
}

}  // namespace imubench
