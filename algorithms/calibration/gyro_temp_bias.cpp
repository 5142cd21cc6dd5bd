#include "algorithms/calibration/gyro_temp_bias.hpp"

#include <Eigen/QR>
#include <algorithm>

#include "algorithms/calibration/common.hpp"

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
  if (s.temp_c.size() != s.y.size())
    return calib::failed("bad_input", "gyro_temp_bias: the session needs temp_c with one value per sample");
  std::vector<double> T;
  std::vector<Vec3> B;
  for (const auto& p : s.poses) {
    if (p.end <= p.begin || p.end > s.y.size()) continue;
    double t = 0.0;
    for (std::size_t i = p.begin; i < p.end; ++i) t += s.temp_c[i];
    T.push_back(t / static_cast<double>(p.end - p.begin));
    B.push_back(calib::pose_mean(s.y, p));
  }
  const std::size_t need = p_.order == 2 ? 4 : 3;
  if (T.size() < need)
    return calib::failed("too_few_poses", "gyro_temp_bias: needs >= " + std::to_string(need) + " static segments");
  const auto [lo, hi] = std::minmax_element(T.begin(), T.end());
  if (*hi - *lo < p_.min_span_c)
    return calib::failed("insufficient_temperature_range",
                         "gyro_temp_bias: temperature span " + std::to_string(*hi - *lo) + " degC < min_span_c");
  double T0 = 0.0;
  for (double t : T) T0 += t;
  T0 /= static_cast<double>(T.size());
  const int nc = p_.order + 1;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(T.size()), nc);
  Eigen::MatrixXd Y(static_cast<Eigen::Index>(T.size()), 3);
  for (std::size_t i = 0; i < T.size(); ++i) {
    const double d = T[i] - T0;
    const auto r = static_cast<Eigen::Index>(i);
    A(r, 0) = 1.0;
    A(r, 1) = d;
    if (nc == 3) A(r, 2) = d * d;
    Y.row(r) = B[i].transpose();
  }
  const Eigen::MatrixXd W = A.colPivHouseholderQr().solve(Y);  // nc x 3
  CalibResult res;
  res.model.A = Mat3::Identity();  // bias-only model: the scale is not identified (identified[] says so)
  res.model.b = W.row(0).transpose();
  res.model.unit_in = s.unit_in;
  res.model.unit_out = s.unit_in;
  res.model.valid = res.model.b.allFinite();
  res.model.identified = {false, false, false, false, false, false, false, false, false, true, true, true};
  std::vector<double> tb{T0};
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) tb.push_back(c < nc ? W(c, a) : 0.0);
  res.extra.push_back({"temp_bias", tb});  // T0, b0[3], b1[3], b2[3]
  res.status = res.model.valid ? Status::ok_status() : Status::failed("bad_input", "gyro_temp_bias: fit not finite");
  return res;
}

}  // namespace imubench
