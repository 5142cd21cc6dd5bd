#include "algorithms/calibration/session.hpp"

#include "algorithms/calibration/common.hpp"

namespace imubench {

bool is_pose_label(const std::string& l) {
  for (const auto& s : calib::six_labels())
    if (l == s) return true;
  return l.rfind("pose_", 0) == 0;
}

bool is_rotation_label(const std::string& l) {
  return l == "x_rot" || l == "y_rot" || l == "z_rot" || l.rfind("turn_", 0) == 0;
}

CalibSession session_from_series(const ImuSeries& s, SensorKind kind, const SessionOptions& o) {
  CalibSession c;
  c.kind = kind;
  c.t_s = s.t_s;
  c.temp_c = s.temp_c;
  TriadUnits u = TriadUnits::si;
  switch (kind) {
    case SensorKind::acc: c.y = s.acc_b; u = s.units.acc; break;
    case SensorKind::gyr: c.y = s.gyr_b; u = s.units.gyr; break;
    case SensorKind::mag: c.y = s.mag_b; u = s.units.mag; break;
  }
  c.unit_in = u == TriadUnits::counts ? "counts" : "si";
  if (kind != SensorKind::acc) c.acc_y = s.acc_b;
  if (kind != SensorKind::mag && s.has_mag) c.mag_y = s.mag_b;
  c.ref_norm = o.ref_norm > 0.0 ? o.ref_norm : (kind == SensorKind::mag ? 1.0 : 9.80665);

  if (s.label.size() == c.y.size() && !s.label.empty()) {
    std::size_t i = 0;
    while (i < s.label.size()) {
      std::size_t j = i;
      while (j < s.label.size() && s.label[j] == s.label[i]) ++j;
      const std::string& l = s.label[i];
      if (is_pose_label(l)) {
        StaticPose p;
        p.begin = i;
        p.end = j;
        p.label = l;
        p.mean = calib::pose_mean(c.y, p);
        p.cov = calib::pose_cov(c.y, p);
        c.poses.push_back(p);
      } else if (is_rotation_label(l)) {
        RotationSection r;
        r.begin = i;
        r.end = j;
        r.label = l;
        if (l == "x_rot") r.axis_b = Vec3::UnitX();
        if (l == "y_rot") r.axis_b = Vec3::UnitY();
        if (l == "z_rot") r.axis_b = Vec3::UnitZ();
        c.rotations.push_back(r);
      }
      i = j;
    }
    return c;
  }
  if (!o.detect_when_unlabelled) return c;
  const std::vector<Vec3>& det = kind == SensorKind::mag ? c.y : (kind == SensorKind::acc ? c.y : c.acc_y);
  c.poses = detect_static_intervals(det, o.detector);
  for (auto& p : c.poses) {  // statistics of the calibrated triad itself
    p.mean = calib::pose_mean(c.y, p);
    p.cov = calib::pose_cov(c.y, p);
  }
  return c;
}

}  // namespace imubench
