#include "algorithms/calibration/camps2009.hpp"

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

const ParamTable<Camps2009::Params>& Camps2009::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_NORM_COMMON_FIELDS(Params),
      choice<Params>("form", &Params::form, {{"published", Params::Form::published}, {"olivares2015", Params::Form::olivares2015}},
                     "parameterisation of C")};
  return t;
}

CalibResult Camps2009::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "camps2009", false, 9, pr, fail)) return fail;
  const calib::CForm form = p_.form == Params::Form::olivares2015 ? calib::CForm::olivares : calib::CForm::camps;
  const calib::MethodFit f = calib::iterative_fit(pr, s, p_, form, calib::NormCost::j2);
  return calib::finish_norm(pr, s, f, "camps2009");
}

}  // namespace imubench
