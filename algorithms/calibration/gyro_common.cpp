#include "algorithms/calibration/gyro_common.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "algorithms/calibration/common.hpp"

namespace imubench::calib {

Vec3 gyro_static_bias(const CalibSession& s) {
  Vec3 sum = Vec3::Zero();
  double n = 0.0;
  for (const auto& p : s.poses) {
    const double k = static_cast<double>(pose_count(p));
    sum += pose_mean(s.y, p) * k;
    n += k;
  }
  return n > 0.0 ? Vec3(sum / n) : Vec3::Zero();
}

Vec3 integrate_trapezoid(const CalibSession& s, std::size_t begin, std::size_t end, const std::vector<Vec3>& b) {
  Vec3 w = Vec3::Zero();
  for (std::size_t n = begin + 1; n < end; ++n) w += 0.5 * (s.y[n - 1] - b[n - 1] + s.y[n] - b[n]) * (s.t_s[n] - s.t_s[n - 1]);
  return w;
}

Status check_saturation(const CalibSession& s, std::size_t begin, std::size_t end, double rail) {
  if (!(rail > 0.0)) return Status::ok_status();  // no declared range: nothing to compare with
  for (std::size_t n = begin; n < end; ++n)
    if (s.y[n].cwiseAbs().maxCoeff() >= 0.995 * rail)
      return Status::failed("bad_input", "gyro sample " + std::to_string(n) + " within 0.5 % of the range (saturated segment)");
  return Status::ok_status();
}

double dropout_step(const CalibSession& s) {
  if (s.t_s.size() < 3) return std::numeric_limits<double>::infinity();
  std::vector<double> steps(s.t_s.size() - 1);
  for (std::size_t n = 1; n < s.t_s.size(); ++n) steps[n - 1] = s.t_s[n] - s.t_s[n - 1];
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return 5.0 * steps[steps.size() / 2];
}

bool has_dropout(const CalibSession& s, std::size_t begin, std::size_t end, double max_step) {
  for (std::size_t n = std::max<std::size_t>(begin, 1); n < end && n < s.t_s.size(); ++n)
    if (s.t_s[n] - s.t_s[n - 1] > max_step) return true;
  return false;
}

std::vector<double> TempBias::values() const { return {T0, b0(0), b0(1), b0(2), b1(0), b1(1), b1(2), b2(0), b2(1), b2(2)}; }

std::optional<TempBias> TempBias::of(const CalibResult& r) {
  for (const auto& [name, v] : r.extra)
    if (name == "temp_bias" && v.size() == 10) {
      TempBias t;
      t.T0 = v[0];
      t.b0 = Vec3(v[1], v[2], v[3]);
      t.b1 = Vec3(v[4], v[5], v[6]);
      t.b2 = Vec3(v[7], v[8], v[9]);
      return t;
    }
  return std::nullopt;
}

Status fit_temp_bias(const CalibSession& s, int order, double min_span_c, const char* who, TempBias& out) {
  const std::string w(who);
  if (s.temp_c.size() != s.y.size()) return Status::failed("bad_input", w + ": the session needs temp_c with one value per sample");
  std::vector<double> T;
  std::vector<Vec3> B;
  for (const auto& p : s.poses) {
    if (p.end <= p.begin || p.end > s.y.size()) continue;
    double t = 0.0;
    for (std::size_t i = p.begin; i < p.end; ++i) t += s.temp_c[i];
    T.push_back(t / static_cast<double>(p.end - p.begin));
    B.push_back(pose_mean(s.y, p));
  }
  const std::size_t need = static_cast<std::size_t>(order) + 2;
  if (T.size() < need) return Status::failed("too_few_poses", w + ": needs >= " + std::to_string(need) + " static segments");
  const auto [lo, hi] = std::minmax_element(T.begin(), T.end());
  if (*hi - *lo < min_span_c)
    return Status::failed("insufficient_temperature_range", w + ": the static poses span " + std::to_string(*hi - *lo) +
                                                                " degC, less than the " + std::to_string(min_span_c) +
                                                                " degC a b(T) fit needs");
  double T0 = 0.0;
  for (double t : T) T0 += t;
  T0 /= static_cast<double>(T.size());
  const int nc = order + 1;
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
  if (!W.allFinite()) return Status::failed("bad_input", w + ": temperature fit not finite");
  out = TempBias{};
  out.T0 = T0;
  out.b0 = W.row(0).transpose();
  out.b1 = W.row(1).transpose();
  if (nc == 3) out.b2 = W.row(2).transpose();
  return Status::ok_status();
}

Status temp_bias_model(const CalibSession& s, int order, const char* who, std::optional<TempBias>& out) {
  out.reset();
  if (order <= 0) return Status::ok_status();
  TempBias t;
  const Status st = fit_temp_bias(s, order, kMinTempSpanC, who, t);
  if (st.is_ok()) out = t;
  return st;
}

std::vector<Vec3> per_sample_bias(const CalibSession& s, const Vec3& constant, const std::optional<TempBias>& temp) {
  std::vector<Vec3> b(s.y.size(), constant);
  if (temp)
    for (std::size_t n = 0; n < b.size(); ++n) b[n] = temp->at(s.temp_c[n]);
  return b;
}

}  // namespace imubench::calib
