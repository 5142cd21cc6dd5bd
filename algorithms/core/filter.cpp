#include "algorithms/core/filter.hpp"

#include <cmath>

namespace imubench {

double limb_angle_of(const Quat& q_eb) {
  const Vec3 v = q_eb.normalized().conjugate() * Vec3::UnitZ();
  return std::atan2(-v.x(), v.z());
}

FilterOutput OrientationFilter::begin_run(const ImuSeries& s, bool with_q, bool with_angle) {
  require_si(s, "orientation filter");
  prepare(s);
  reset(s.fs_hz, nullptr);
  FilterOutput out;
  if (with_q) out.q_eb.reserve(s.size());
  if (with_angle) out.angle_rad.reserve(s.size());
  return out;
}

FilterOutput OrientationFilter::run_streaming(const ImuSeries& s, bool with_q, bool with_angle) {
  with_angle = with_angle || angle_is_output();
  FilterOutput out = begin_run(s, with_q, with_angle);
  const bool mag = uses_mag() && s.has_mag;
  for (std::size_t k = 0; k < s.size(); ++k) {
    update(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    if (with_q) out.q_eb.push_back(q_eb());
    if (with_angle) out.angle_rad.push_back(angle());
  }
  return out;
}

std::vector<FilterOutput> OrientationFilter::run_lanes(const std::vector<OrientationFilter*>& lanes, const ImuSeries& s, bool with_q,
                                                       bool with_angle) {
  std::vector<FilterOutput> out;
  out.reserve(lanes.size());
  for (OrientationFilter* f : lanes) out.push_back(f->run(s, with_q, with_angle));
  return out;
}

}  // namespace imubench
