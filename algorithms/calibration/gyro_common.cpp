#include "algorithms/calibration/gyro_common.hpp"

#include <cmath>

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

Vec3 integrate_trapezoid(const CalibSession& s, std::size_t begin, std::size_t end, const Vec3& b) {
  Vec3 w = Vec3::Zero();
  for (std::size_t n = begin + 1; n < end; ++n) w += 0.5 * (s.y[n - 1] + s.y[n] - 2.0 * b) * (s.t_s[n] - s.t_s[n - 1]);
  return w;
}

Status check_saturation(const CalibSession& s, std::size_t begin, std::size_t end, double rail) {
  if (!(rail > 0.0)) return Status::ok_status();  // no declared range: nothing to compare with
  for (std::size_t n = begin; n < end; ++n)
    if (s.y[n].cwiseAbs().maxCoeff() >= 0.995 * rail)
      return Status::failed("bad_input", "gyro sample " + std::to_string(n) + " within 0.5 % of the range (saturated segment)");
  return Status::ok_status();
}

}  // namespace imubench::calib
