// Small hand-made signals for the detector tests (independent of the synthesizer): rest segments
// with gravity along a fixed direction, and a walking-like sinusoidal motion between them.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/types.hpp"
#include "tests/support/random_draws.hpp"

namespace imubench::test {

struct LabelledSignal {
  ImuSeries series;
  std::vector<std::uint8_t> active;  ///< reference: 1 in the motion segment
};

/// rest_s of rest, motion_s of motion (freq_hz, acc_amp_g along a body axis mixed with gravity,
/// gyr_amp_dps), rest_s of rest; white noise sigma_a (g), sigma_w (deg/s). Gravity along `g_dir`.
inline LabelledSignal rest_motion_rest(double fs = 40.0, double rest_s = 10.0, double motion_s = 10.0,
                                       double freq_hz = 1.8, double acc_amp_g = 0.3, double gyr_amp_dps = 100.0,
                                       double sigma_a_g = 0.01, double sigma_w_dps = 1.0, unsigned seed = 7,
                                       Vec3 g_dir = Vec3(0.3, -0.5, 0.81)) {
  LabelledSignal out;
  auto& s = out.series;
  s.fs_hz = fs;
  s.source = "test:rest_motion_rest";
  const std::size_t n_rest = static_cast<std::size_t>(std::lround(rest_s * fs));
  const std::size_t n_mot = static_cast<std::size_t>(std::lround(motion_s * fs));
  const std::size_t n = 2 * n_rest + n_mot;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const Vec3 gdir = g_dir.normalized();
  const Vec3 ax1 = gdir.unitOrthogonal();
  const Vec3 ax2 = gdir.cross(ax1);
  const double g = kStandardGravity;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fs;
    s.t_s.push_back(t);
    Vec3 a = g * gdir;
    Vec3 w = Vec3::Zero();
    const bool moving = k >= n_rest && k < n_rest + n_mot;
    if (moving) {
      const double ph = 2.0 * kPi * freq_hz * (t - rest_s);
      a += acc_amp_g * g * (std::sin(ph) * gdir + 0.5 * std::cos(ph) * ax1);
      w = deg2rad(gyr_amp_dps) * (std::sin(ph) * ax2 + 0.3 * std::cos(2 * ph) * gdir);
    }
    a += sigma_a_g * g * test::draw_vec3(rng, nd);
    w += deg2rad(sigma_w_dps) * test::draw_vec3(rng, nd);
    s.acc_b.push_back(a);
    s.gyr_b.push_back(w);
    out.active.push_back(moving ? 1 : 0);
  }
  return out;
}

/// Noiseless constant gravity along g_dir, zero rate.
inline ImuSeries constant_gravity(std::size_t n, Vec3 g_dir, double fs = 40.0, double g = kStandardGravity) {
  ImuSeries s;
  s.fs_hz = fs;
  s.source = "test:constant";
  for (std::size_t k = 0; k < n; ++k) {
    s.t_s.push_back(static_cast<double>(k) / fs);
    s.acc_b.push_back(g * g_dir.normalized());
    s.gyr_b.push_back(Vec3::Zero());
  }
  return s;
}

}  // namespace imubench::test
