#include "algorithms/calibration/ligriffiths2004.hpp"

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/quadric.hpp"

namespace imubench {

CalibResult Ligriffiths2004::calibrate(const CalibSession& s) const {
  calib::Prepared pr;
  CalibResult fail;
  if (!calib::prepare_norm(s, p_, "ligriffiths2004", false, 10, pr, fail)) return fail;
  const calib::EllipsoidFit e = calib::ligriffiths_fit(pr.y, pr.ref);
  calib::MethodFit f;
  f.C = e.C;
  f.b = e.b;
  f.status = e.status;
  return calib::finish_norm(pr, s, f, "ligriffiths2004");
}

}  // namespace imubench
