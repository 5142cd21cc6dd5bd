#include "algorithms/calibration/gyro_temp_bias.hpp"

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/gyro_common.hpp"

namespace imubench {

Descriptor GyroTempBias::describe() {
  Descriptor d;
  d.needs.aiding = {SensorKind::acc};
  return d;
}

const ParamTable<GyroTempBias::Params>& GyroTempBias::param_table() {
  static const ParamTable<Params> t{
      integer<Params, int>("order", &Params::order, 1, 2, "", "polynomial order of b(T)"),
      real<Params>("min_span_c", &Params::min_span_c, 0.0, 100.0, "degC", "smallest temperature span")};
  return t;
}

CalibResult GyroTempBias::calibrate(const CalibSession& s) const {
  if (Status st = calib::check_finite(s.y, "gyro_temp_bias"); st.is_failed()) return calib::failed(st.code, st.message);
  calib::TempBias tb;
  if (Status st = calib::fit_temp_bias(s, p_.order, p_.min_span_c, "gyro_temp_bias", tb); st.is_failed())
    return calib::failed(st.code, st.message);
  CalibResult res;
  res.model.A = Mat3::Identity();  // bias-only model: the scale is not identified (identified[] says so)
  res.model.b = tb.b0;
  res.model.unit_in = s.unit_in;
  res.model.unit_out = s.unit_in;
  res.model.valid = true;
  res.model.identified = {false, false, false, false, false, false, false, false, false, true, true, true};
  res.extra.push_back({"temp_bias", tb.values()});
  res.status = Status::ok_status();
  return res;
}

}  // namespace imubench
