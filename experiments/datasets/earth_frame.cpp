#include "experiments/datasets/earth_frame.hpp"

#include <cmath>
#include <stdexcept>

namespace imubench::datasets {

EarthFrame parse_earth_frame(const std::string& s) {
  if (s == "enu") return EarthFrame::enu;
  if (s == "ned") return EarthFrame::ned;
  if (s == "nwu") return EarthFrame::nwu;
  throw std::invalid_argument("unknown earth frame \"" + s + "\" (known: enu, ned, nwu)");
}

const char* frame_name(EarthFrame f) { return f == EarthFrame::enu ? "enu" : f == EarthFrame::ned ? "ned" : "nwu"; }

Quat enu_to(EarthFrame f) {
  const double h = std::sqrt(0.5);
  switch (f) {
    case EarthFrame::ned:
      return Quat(0.0, h, h, 0.0);  // 180 deg about (east + north): (e, n, u) -> (n, e, -u)
    case EarthFrame::nwu:
      return Quat(h, 0.0, 0.0, -h);  // -90 deg about up: (e, n, u) -> (n, -e, u)
    default:
      return Quat::Identity();
  }
}

Quat from_enu(const Quat& q_eb, EarthFrame f) { return f == EarthFrame::enu ? q_eb : enu_to(f) * q_eb; }
Quat to_enu(const Quat& q_fb, EarthFrame f) { return f == EarthFrame::enu ? q_fb : enu_to(f).conjugate() * q_fb; }

}  // namespace imubench::datasets
