// Building blocks of daily_activity's periodic bouts (docs/synth.md, "Variability"): the phase and
// gain of a walk, run or small bout when its cadence and amplitude vary from stride to stride and
// drift over the bout, and the foot's stance-and-swing pitch waveform. Everything is C^2 with exact
// derivatives (D2), so omega_b stays the exact derivative of q_eb.
#pragma once

#include "synth/motion.hpp"

namespace imubench::synth {

/// Slow random modulation of a periodic bout (stream VARIATION): step frequency
/// w(tau) = w0 (1 + c s_c(tau)) and gain m(tau) = (1 + d (2 tau / T - 1)) (1 + a s_a(tau)), where
/// s_c, s_a are sums of three sines of unit rms with periods of 5-20 steps. Off: w0 tau and 1.
struct Modulation {
  bool on = false;
  double cadence = 0.0, amplitude = 0.0, drift = 0.0, T = 1.0;
  double c_w[3] = {}, c_ph[3] = {}, a_w[3] = {}, a_ph[3] = {};

  /// Draws the modulation of a bout of length T at step frequency f (no draw when every x is 0).
  static Modulation draw_for(const DailyParams& p, double f, double T, SeqRng& vary);
  /// phi(tau) = integral of w, with phi' = w and phi''.
  D2 phase(double w0, double tau) const;
  D2 gain(double tau) const;
};

/// k phi + phi0 through sin, times A: {A sin, A cos k phi', A (cos k phi'' - sin k^2 phi'^2)}.
D2 sine_of_phase(double A, double k, const D2& phase, double phi0);

/// The foot's pitch over one stride: still during the stance fraction d, then one C^2 swing
/// g(v) = sin(2 pi v) sin^2(pi v), v in [0, 1] across the swing, |g'| <= 2 pi. `stride_phase`
/// is the stride's phase (2 pi per stride) with its derivatives.
D2 foot_swing(double A, double d, const D2& stride_phase);
/// Forward and vertical foot acceleration in the swing (0 in the stance), zero mean over a stride.
Vec3 foot_swing_acc(double fwd, double up, double d, double stride_phase);

}  // namespace imubench::synth
