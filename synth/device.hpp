// The sensor error model of one triad (docs/synth.md#static-model, #stochastic-terms): a drawn
// static device plus the per-sample stochastic terms, y = S·T·M·(W u + h) + b0 + β(t) + n [+ G f],
// saturation, ADC.
#pragma once

#include "synth/params.hpp"
#include "synth/rng.hpp"

namespace imubench::synth {

struct TriadDevice {
  SensorKind kind = SensorKind::acc;
  Mat3 STM = Mat3::Identity(), W = Mat3::Identity(), G = Mat3::Zero();
  Vec3 h = Vec3::Zero(), b0 = Vec3::Zero(), c1 = Vec3::Zero();
  double c2 = 0.0;
  Vec3 sigma = Vec3::Zero();  ///< white sd per axis (SI); per axis so snr_db can set each
  double K_rw = 0.0, sigma_gm = 0.0, tau_gm = 100.0;
  double range = 0.0;
  Vec3 gain = Vec3::Ones(), zero = Vec3::Zero(), lsb = Vec3::Zero();
  double cmin = -1e300, cmax = 1e300;
  bool counts = false, quantize = false;
  SensorModel model;  ///< static part in output units (truth)

  /// Output-unit bias for the SI offset b (b0 + β, plus S T M h for mag).
  Vec3 out_bias(const Vec3& b_si) const { return counts ? Vec3(zero + gain.cwiseProduct(b_si)) : b_si; }
  /// Saturation, then ADC or LSB quantization; returns true when any axis saturated.
  bool output(const Vec3& y_phys, Vec3& y) const {
    bool sat = false;
    Vec3 s = y_phys;
    if (range > 0.0)
      for (int i = 0; i < 3; ++i) {
        if (std::fabs(s[i]) > range) sat = true;
        s[i] = std::clamp(s[i], -range, range);
      }
    if (counts) {
      for (int i = 0; i < 3; ++i) {
        const double c = zero[i] + gain[i] * s[i];
        y[i] = quantize ? std::clamp(std::floor(c + 0.5), cmin, cmax) : c;
      }
    } else if (quantize) {
      for (int i = 0; i < 3; ++i) y[i] = lsb[i] > 0.0 ? lsb[i] * std::floor(s[i] / lsb[i] + 0.5) : s[i];
    } else {
      y = s;
    }
    return sat;
  }
};

/// Draws the device from `model_key` (stream MODEL_*); `nominal` = the preset's nominal device.
TriadDevice draw_device(const TriadParams& p, std::uint64_t model_key, bool nominal, double fs_hz, bool counts);

}  // namespace imubench::synth
