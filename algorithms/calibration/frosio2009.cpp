#include "algorithms/calibration/frosio2009.hpp"

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Frosio2009::Params>& Frosio2009::param_table() {
  static const ParamTable<Params> t{IMUBENCH_NORM_COMMON_FIELDS(Params),
        boolean<Params>("noise_correction", &Params::noise_correction, "tr(C Sigma Cᵀ)/n_p correction")};
  return t;
}

CalibResult Frosio2009::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "frosio2009", true, 9, pr, fail)) return fail;
  std::vector<Mat3> cov;
  if (p_.noise_correction && pr.pose_means)
    for (const auto& ps : s.poses) cov.push_back(calib::pose_cov(s.y, ps) / static_cast<double>(calib::pose_count(ps)));
  const calib::MethodFit f = calib::iterative_fit(pr, s, p_, calib::CForm::symmetric, calib::NormCost::j2, cov);
  return calib::finish_norm(pr, s, f, "frosio2009");
}

}  // namespace imubench
