#include "algorithms/calibration/merayo2000.hpp"

#include <Eigen/QR>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Merayo2000::Params>& Merayo2000::param_table() {
  static const ParamTable<Params> t{IMUBENCH_NORM_COMMON_FIELDS(Params)};
  return t;
}

CalibResult Merayo2000::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "merayo2000", false, 9, pr, fail)) return fail;
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  const Eigen::MatrixXd D = calib::quadric_design(pr.y, nz);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(D.leftCols(9));
  if (qr.rank() < 9) return calib::failed("degenerate_geometry", "merayo2000: the quadric design has rank < 9");
  calib::Vec10 v;
  v.head<9>() = qr.solve(Eigen::VectorXd::Ones(D.rows()));
  v(9) = -1.0;
  const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::symmetric);
  calib::MethodFit f;
  f.C = e.C;
  f.b = e.b;
  f.status = e.status;
  return calib::finish_norm(pr, s, f, "merayo2000");
}

}  // namespace imubench
