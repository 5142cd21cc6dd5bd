#include "algorithms/calibration/skog2006.hpp"

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Skog2006::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "skog2006", true, 9, pr, fail)) return fail;
  const calib::MethodFit f = calib::iterative_fit(pr, s, p_, calib::CForm::skog, calib::NormCost::j1);
  return calib::finish_norm(pr, s, f, "skog2006");
}

}  // namespace imubench
