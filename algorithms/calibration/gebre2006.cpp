#include "algorithms/calibration/gebre2006.hpp"

#include <Eigen/QR>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Gebre2006::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "gebre2006", false, 9, pr, fail)) return fail;
  // Step 1: x² = [-y², -z², x, y, z, 1]·w (axis-aligned ellipsoid), on normalised data.
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  const auto n = static_cast<Eigen::Index>(pr.y.size());
  Eigen::MatrixXd A(n, 6);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vec3 x = nz.apply(pr.y[static_cast<std::size_t>(k)]);
    A.row(k) << -x.y() * x.y(), -x.z() * x.z(), x.x(), x.y(), x.z(), 1.0;
    rhs(k) = x.x() * x.x();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  calib::Start st;
  bool ok = qr.rank() == 6;
  if (ok) {
    const Eigen::VectorXd w = qr.solve(rhs);
    calib::Vec10 v;  // x² + w0 y² + w1 z² - w2 x - w3 y - w4 z - w5 = 0
    v << 1.0, w(0), w(1), 0, 0, 0, -w(2) / 2, -w(3) / 2, -w(4) / 2, -w(5);
    const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::symmetric);
    ok = e.status.is_ok();
    st.C = e.C;
    st.b = e.b;
    st.which = "gebre2006 step 1";
  }
  calib::MethodFit f = calib::iterative_fit(pr, s, p_, calib::CForm::lower, calib::NormCost::j1, {}, ok ? &st : nullptr);
  if (!ok) f.start += " (step 1 not PD)";
  return calib::finish_norm(pr, s, f, "gebre2006");
}

}  // namespace imubench
