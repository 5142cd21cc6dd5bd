#include <string>

#include "algorithms/core/conventions.hpp"
#include "experiments/datasets/calibration_sessions.hpp"

namespace imubench::datasets {

void sections_from_labels(ImuSeries& s) {
  if (!s.truth) s.truth = Truth{};
  Truth& t = *s.truth;
  t.poses.clear();
  t.turns.clear();
  const std::size_t n = s.label.size();
  std::size_t k = 0;
  while (k < n) {
    const std::string& lab = s.label[k];
    std::size_t e = k + 1;
    while (e < n && s.label[e] == lab) ++e;
    if (!lab.empty()) {
      const bool turn = lab.find("rot") != std::string::npos || lab.rfind("turn", 0) == 0;
      if (turn) {
        Turn tr;
        tr.start = k;
        tr.end = e;
        tr.label = lab;
        if (lab.size() == 5 && lab[1] == '_') tr.axis_b = lab[0] == 'x' ? Vec3::UnitX() : lab[0] == 'y' ? Vec3::UnitY() : Vec3::UnitZ();
        tr.angle_rad = tr.told_rad = 2.0 * kPi;
        t.turns.push_back(tr);
      } else {
        Pose p;
        p.start = k;
        p.end = e;
        p.label = lab;
        t.poses.push_back(p);
      }
    }
    k = e;
  }
}

}  // namespace imubench::datasets
