#include "algorithms/calibration/gyro_mag_aided.hpp"

namespace imubench {

Descriptor GyroMagAided::describe() {
  Descriptor d;
  d.needs.aiding = {SensorKind::acc, SensorKind::mag};  // the field's direction from a calibrated magnetometer
  return d;
}

const ParamTable<GyroMagAided::Params>& GyroMagAided::param_table() {
  static const ParamTable<Params> t{IMUBENCH_AIDED_FIELDS(Params)};
  return t;
}

CalibResult GyroMagAided::calibrate(const CalibSession& s) const { return calib::aided_calibrate(s, p_, true, "gyro_mag_aided"); }

}  // namespace imubench
