#include "algorithms/calibration/gyro_mag_aided.hpp"

#include "algorithms/calibration/gyro_aided.hpp"

namespace imubench {

const ParamTable<GyroMagAided::Params>& GyroMagAided::param_table() {
  static const ParamTable<Params> t{
      boolean<Params>("refine_bias", &Params::refine_bias, "also fit the gyro bias"),
      real<Params>("nominal_sensitivity", &Params::nominal_sensitivity, 0.0, 1e9, "raw/(rad/s)", "start sensitivity; 0 = auto"),
      real<Params>("norm_gate", &Params::norm_gate, 0.0, 1.0, "", "reference-norm gate (fraction of the median)")};
  return t;
}

CalibResult GyroMagAided::calibrate(const CalibSession& s) const {
  calib::AidedOptions o;
  o.refine_bias = p_.refine_bias;
  o.nominal_sensitivity = p_.nominal_sensitivity;
  o.norm_gate = p_.norm_gate;
  return calib::aided_gyro_fit(s, s.mag_y, o, "gyro_mag_aided");
}

}  // namespace imubench
