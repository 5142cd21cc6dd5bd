#include "algorithms/core/types.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace imubench {

const char* activity_name(Activity a) {
  switch (a) {
    case Activity::rest: return "rest";
    case Activity::walk: return "walk";
    case Activity::run: return "run";
    case Activity::sit_stand: return "sit_stand";
    case Activity::jump: return "jump";
    case Activity::lie_down: return "lie_down";
    case Activity::small: return "small";
    case Activity::rotate: return "rotate";
    case Activity::translate: return "translate";
    case Activity::pose: return "pose";
    case Activity::turn: return "turn";
  }
  return "?";
}

Vec3 Earth::m_e() const {
  const double ci = std::cos(mag_dip_rad), si = std::sin(mag_dip_rad);
  return mag_field_ut * Vec3(ci * std::sin(mag_declination_rad), ci * std::cos(mag_declination_rad), -si);
}

void require_si(const ImuSeries& s, const char* who, bool need_mag) {
  const std::string name(who);
  if (s.units.acc != TriadUnits::si || s.units.gyr != TriadUnits::si || (s.has_mag && s.units.mag != TriadUnits::si))
    throw std::invalid_argument(name + ": the series '" + s.source +
                                "' is in raw counts; filters and detectors need SI units (calibrate it first)");
  const std::size_t n = s.t_s.size();
  if (s.acc_b.size() != n || s.gyr_b.size() != n || (s.has_mag && s.mag_b.size() != n))
    throw std::invalid_argument(name + ": the series '" + s.source + "' has channels of different lengths");
  if (need_mag && !s.has_mag) throw std::invalid_argument(name + ": the series '" + s.source + "' has no magnetometer");
}

}  // namespace imubench
