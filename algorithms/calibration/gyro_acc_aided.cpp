#include "algorithms/calibration/gyro_acc_aided.hpp"

namespace imubench {

Descriptor GyroAccAided::describe() {
  Descriptor d;
  d.needs.aiding = {SensorKind::acc};
  return d;
}

const ParamTable<GyroAccAided::Params>& GyroAccAided::param_table() {
  static const ParamTable<Params> t{IMUBENCH_AIDED_FIELDS(Params)};
  return t;
}

CalibResult GyroAccAided::calibrate(const CalibSession& s) const { return calib::aided_calibrate(s, p_, false, "gyro_acc_aided"); }

}  // namespace imubench
