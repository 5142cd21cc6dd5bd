#include "algorithms/calibration/bonnet2009.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Bonnet2009::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "bonnet2009", false, 11, pr, fail)) return fail;
  const calib::Normalisation nz = calib::Normalisation::of(pr.y);
  const Eigen::Matrix<double, 10, 10> R =
      calib::streamed_r(pr.y.size(), 10, [&](std::size_t k, double* o) { calib::quadric_row(nz.apply(pr.y[k]), o); });
  Eigen::JacobiSVD<Eigen::Matrix<double, 10, 10>> svd(R, Eigen::ComputeFullV);
  const calib::Vec10 v = svd.matrixV().col(9);
  const calib::EllipsoidFit e = calib::extract_ellipsoid(v, nz, pr.ref, calib::RootForm::upper_cholesky);
  calib::MethodFit f;
  f.C = e.C;
  f.b = e.b;
  f.status = e.status;
  return calib::finish_norm(pr, s, f, "bonnet2009");
}

}  // namespace imubench
