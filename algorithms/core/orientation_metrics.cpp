#include "algorithms/core/orientation_metrics.hpp"

#include <cmath>
#include <limits>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"

namespace imubench {

double angle_rmse_deg(const std::vector<double>& est, const std::vector<double>& ref, std::size_t n0) {
  double se = 0.0;
  std::size_t n = 0;
  const std::size_t end = std::min(est.size(), ref.size());
  for (std::size_t k = n0; k < end; ++k) {
    if (std::isnan(ref[k])) continue;
    const double e = rad2deg(est[k] - ref[k]);
    se += e * e;
    ++n;
  }
  return n > 0 ? std::sqrt(se / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
}

namespace {
bool usable(const Quat& q) { return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()); }
}  // namespace

OrientationRmse broad_rmse(const std::vector<Quat>& q_est, const std::vector<Quat>& q_ref,
                           const std::vector<std::uint8_t>& mask, bool remove_heading_offset, std::size_t n0) {
  const std::size_t end = std::min(q_est.size(), q_ref.size());
  auto counts = [&](std::size_t k) { return (mask.empty() || (k < mask.size() && mask[k] != 0)) && usable(q_ref[k]) && usable(q_est[k]); };
  Quat offset = Quat::Identity();
  if (remove_heading_offset) {
    double sc = 0.0, ss = 0.0;
    for (std::size_t k = n0; k < end; ++k) {
      if (!counts(k)) continue;
      Quat e = (q_est[k].normalized() * q_ref[k].normalized().conjugate()).normalized();
      if (e.w() < 0) e.coeffs() = -e.coeffs();
      const double d = 2.0 * std::atan2(e.z(), e.w());
      sc += std::cos(d), ss += std::sin(d);
    }
    const double delta = std::atan2(ss, sc);
    offset = Quat(Eigen::AngleAxisd(-delta, Vec3::UnitZ()));
  }
  OrientationRmse r;
  double st = 0.0, sh = 0.0, si = 0.0;
  for (std::size_t k = n0; k < end; ++k) {
    if (!counts(k)) continue;
    const AttitudeError e = attitude_error(offset * q_est[k], q_ref[k]);
    st += e.total_rad * e.total_rad, sh += e.heading_rad * e.heading_rad, si += e.inclination_rad * e.inclination_rad;
    ++r.samples;
  }
  if (r.samples == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.total_deg = r.heading_deg = r.inclination_deg = nan;
    return r;
  }
  const double n = static_cast<double>(r.samples);
  r.total_deg = rad2deg(std::sqrt(st / n)), r.heading_deg = rad2deg(std::sqrt(sh / n)), r.inclination_deg = rad2deg(std::sqrt(si / n));
  return r;
}

}  // namespace imubench
