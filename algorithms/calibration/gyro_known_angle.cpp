#include "algorithms/calibration/gyro_known_angle.hpp"

#include <cmath>
#include <optional>

#include "algorithms/calibration/common.hpp"
#include "algorithms/calibration/gyro_common.hpp"
#include "algorithms/core/conventions.hpp"

namespace imubench {

Descriptor GyroKnownAngle::describe() {
  Descriptor d;
  d.needs.body_axis_turns = true;
  d.needs.aiding = {SensorKind::acc};
  return d;
}

const ParamTable<GyroKnownAngle::Params>& GyroKnownAngle::param_table() {
  static const ParamTable<Params> t{
      integer<Params, int>("min_turns", &Params::min_turns, 1, 1000, "", "fewest turns in total"),
      real<Params>("told_angle_deg", &Params::told_angle_deg, -7200, 7200, "deg", "told angle when the session has none"),
      integer<Params, int>("temp_order", &Params::temp_order, 0, 2, "", "bias model: 0 pose mean, 1 or 2 b(T) of that order")};
  return t;
}

CalibResult GyroKnownAngle::calibrate(const CalibSession& s) const {
  if (Status st = calib::check_finite(s.y, "gyro_known_angle"); st.is_failed()) return calib::failed(st.code, st.message);
  if (s.poses.empty()) return calib::failed("too_few_poses", "gyro_known_angle: needs a static segment for the bias");
  if (s.t_s.size() != s.y.size()) return calib::failed("bad_input", "gyro_known_angle: t_s needs one time per sample");
  std::optional<calib::TempBias> temp;
  if (Status st = calib::temp_bias_model(s, p_.temp_order, "gyro_known_angle", temp); st.is_failed())
    return calib::failed(st.code, st.message);
  const Vec3 b = temp ? temp->b0 : calib::gyro_static_bias(s);
  const std::vector<Vec3> b_n = calib::per_sample_bias(s, b, temp);
  Vec3 ksum = Vec3::Zero(), k2sum = Vec3::Zero(), cnt = Vec3::Zero();
  for (const auto& r : s.rotations) {
    if (r.end <= r.begin + 1 || r.end > s.y.size()) continue;
    const double told = r.told_rad != 0.0 ? r.told_rad : deg2rad(p_.told_angle_deg);
    if (told == 0.0) return calib::failed("bad_input", "gyro_known_angle: turn '" + r.label + "' has no told angle");
    int axis = 0;
    if (r.axis_b.squaredNorm() > 0.0) r.axis_b.cwiseAbs().maxCoeff(&axis);
    else if (r.label == "y_rot") axis = 1;
    else if (r.label == "z_rot") axis = 2;
    if (Status st = calib::check_saturation(s, r.begin, r.end); st.is_failed()) return calib::failed(st.code, st.message);
    const Vec3 w = calib::integrate_trapezoid(s, r.begin, r.end, b_n);
    const double k = w(axis) / told;
    ksum(axis) += k;
    k2sum(axis) += k * k;
    cnt(axis) += 1.0;
  }
  if (cnt.sum() < p_.min_turns || (cnt.array() == 0.0).any())
    return calib::failed("too_few_poses", "gyro_known_angle: needs >= " + std::to_string(p_.min_turns) +
                                              " turns with every axis turned at least once");
  const Vec3 k = ksum.cwiseQuotient(cnt);
  if (!((k.array() > 0.0).all()))
    return calib::failed("improper_axes", "gyro_known_angle: a scale factor is <= 0 (told angle sign opposite to the data)");
  CalibResult res;
  res.model = SensorModel::from_affine(k.asDiagonal(), b);
  res.model.unit_in = s.unit_in;
  res.model.unit_out = "rad_s";
  res.model.identified = {true, true, true, false, false, false, false, false, false, true, true, true};
  const Vec3 sd = (k2sum.cwiseQuotient(cnt) - k.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  res.extra.push_back({"k_sd", {sd(0), sd(1), sd(2)}});
  if (temp) res.extra.push_back({"temp_bias", temp->values()});
  res.status = Status::ok_status();
  return res;
}

}  // namespace imubench
