#include "algorithms/calibration/merayo2000.hpp"

#include <Eigen/QR>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Merayo2000::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "merayo2000", false, 9, pr, fail)) return fail;
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  // The design's tenth column is the right-hand side (ones): R of [D9 | 1] gives the LS solution
  // as R11 v9 = r12 (the same as QR of D9 applied to 1).
  const Eigen::MatrixXd R =
      calib::streamed_r(pr.y.size(), 10, [&](std::size_t k, double* o) { calib::quadric_row(nz.apply(pr.y[k]), o); });
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(R.topLeftCorner(9, 9));
  if (qr.rank() < 9) return calib::failed("degenerate_geometry", "merayo2000: the quadric design has rank < 9");
  calib::Vec10 v;
  v.head<9>() = qr.solve(Eigen::VectorXd(R.col(9).head(9)));
  v(9) = -1.0;
  const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::symmetric);
  calib::MethodFit f;
  f.C = e.C;
  f.b = e.b;
  f.status = e.status;
  return calib::finish_norm(pr, s, f, "merayo2000");
}

}  // namespace imubench
