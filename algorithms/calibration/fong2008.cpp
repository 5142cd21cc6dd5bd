#include "algorithms/calibration/fong2008.hpp"

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Fong2008::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "fong2008", true, 9, pr, fail)) return fail;
  const calib::MethodFit f = calib::iterative_fit(pr, s, p_, calib::CForm::fong, calib::NormCost::j1);
  return calib::finish_norm(pr, s, f, "fong2008");
}

}  // namespace imubench
