#include "algorithms/calibration/jurman2007.hpp"

#include <Eigen/QR>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Jurman2007::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "jurman2007", false, 9, pr, fail)) return fail;
  // a + b + c = 1: substitute c = 1 - a - b; unknowns [a b f g h p q r d], rhs -z².
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  // Rows [x² - z², y² - z², 2yz, 2xz, 2xy, 2x, 2y, 2z, 1 | -z²]: R11 w = r12 is the LS solution.
  const Eigen::MatrixXd R = calib::streamed_r(pr.y.size(), 10, [&](std::size_t k, double* o) {
    double d[10];
    calib::quadric_row(nz.apply(pr.y[k]), d);
    o[0] = d[0] - d[2];
    o[1] = d[1] - d[2];
    for (int j = 3; j < 10; ++j) o[j - 1] = d[j];
    o[9] = -d[2];
  });
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(R.topLeftCorner(9, 9));
  if (qr.rank() < 9) return calib::failed("degenerate_geometry", "jurman2007: the constrained design has rank < 9");
  const Eigen::VectorXd w = qr.solve(Eigen::VectorXd(R.col(9).head(9)));
  calib::Vec10 v;
  v << w(0), w(1), 1.0 - w(0) - w(1), w(2), w(3), w(4), w(5), w(6), w(7), w(8);
  const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::symmetric);
  calib::MethodFit f;
  f.C = e.C;
  f.b = e.b;
  f.status = e.status;
  return calib::finish_norm(pr, s, f, "jurman2007");
}

}  // namespace imubench
