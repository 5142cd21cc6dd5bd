// Runs a filter and a detector from the installed imubench on a signal made here: 10 s at 100 Hz,
// at rest for 5 s, then turning about z at 1 rad/s. Prints what it got; exits 1 when the results
// are not what the signal implies (no tilt, a yaw near 5 rad; rest, then motion).
#include <cmath>
#include <cstdio>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"

int main() {
  using namespace imubench;
  ImuSeries s;
  s.fs_hz = 100.0;
  for (int k = 0; k < 1000; ++k) {
    s.t_s.push_back(k / 100.0);
    s.gyr_b.emplace_back(0.0, 0.0, k < 500 ? 0.0 : 1.0);
    s.acc_b.emplace_back(0.0, 0.0, 9.80665);
  }
  const auto filter = make_filter("madgwick", {{"beta", 0.05}});
  const FilterOutput f = filter->run(s);
  const Vec3 euler = quat_to_euler_zyx(f.q_eb.back());
  const auto detector = make_detector("ared");  // angular-rate energy: rest, then the turn
  const DetectorOutput d = detector->run(s);
  int rest = 0, moving = 0;
  for (int k = 100; k < 400; ++k) rest += d.active[k] == 0;
  for (int k = 600; k < 900; ++k) moving += d.active[k] == 1;
  std::printf("madgwick: final roll %.4f pitch %.4f yaw %.4f rad; ared: %d/300 rest samples at rest, %d/300 moving samples active\n",
              euler.x(), euler.y(), euler.z(), rest, moving);
  const bool ok = std::abs(euler.x()) < 1e-6 && std::abs(euler.y()) < 1e-6 && std::abs(std::remainder(euler.z() - 5.0, 2 * kPi)) < 0.05 &&
                  rest >= 290 && moving >= 290;
  return ok ? 0 : 1;
}
