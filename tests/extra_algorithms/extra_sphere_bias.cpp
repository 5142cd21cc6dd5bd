#include "tests/extra_algorithms/extra_sphere_bias.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace imubench {

const ParamTable<ExtraSphereBias::Params>& ExtraSphereBias::param_table() {
  static const ParamTable<Params> t{choice("sensor", &Params::sensor, {"acc", "mag"}, "the triad calibrated")};
  return t;
}

CalibResult ExtraSphereBias::calibrate(const CalibSession& s) const {
  CalibResult r;
  if (s.y.size() < 4) {
    r.status = Status::failed("too_few_samples", "a sphere fit needs at least 4 samples");
    return r;
  }
  Eigen::MatrixXd A(static_cast<Eigen::Index>(s.y.size()), 4);
  Eigen::VectorXd rhs(A.rows());
  for (std::size_t k = 0; k < s.y.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    A.row(i) << 2.0 * s.y[k].transpose(), 1.0;
    rhs(i) = s.y[k].squaredNorm();
  }
  const Eigen::Vector4d x = A.colPivHouseholderQr().solve(rhs);
  const Vec3 b = x.head<3>();
  const double r2 = x(3) + b.squaredNorm();
  if (!(r2 > 0.0) || !b.allFinite()) {
    r.status = Status::failed("degenerate", "the samples do not span a sphere");
    return r;
  }
  r.model = SensorModel::from_affine(Mat3::Identity() * (std::sqrt(r2) / s.ref_norm), b);
  // Only the common scale and the offset are estimated: axes, angles and per-axis scales are not.
  r.model.identified = {false, false, false, false, false, false, false, false, false, true, true, true};
  return r;
}

}  // namespace imubench
