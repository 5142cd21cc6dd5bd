#include "synth/gait.hpp"

#include <cmath>

namespace imubench::synth {

Modulation Modulation::draw_for(const DailyParams& p, double f, double T, SeqRng& vary) {
  Modulation m;
  if (p.gait_cadence_cv.hi <= 0.0 && p.gait_amp_cv.hi <= 0.0 && p.bout_drift.hi <= 0.0) return m;
  m.on = true;
  m.T = T;
  m.cadence = draw(vary, p.gait_cadence_cv);
  m.amplitude = draw(vary, p.gait_amp_cv);
  m.drift = draw(vary, p.bout_drift) * (vary.uniform() < 0.5 ? -1.0 : 1.0);
  for (int i = 0; i < 3; ++i) {
    m.c_w[i] = 2.0 * kPi * f * vary.uniform(0.05, 0.2);
    m.c_ph[i] = 2.0 * kPi * vary.uniform();
    m.a_w[i] = 2.0 * kPi * f * vary.uniform(0.05, 0.2);
    m.a_ph[i] = 2.0 * kPi * vary.uniform();
  }
  return m;
}

namespace {
const double kUnitRms = std::sqrt(2.0 / 3.0);  // three sines of this amplitude have rms 1
}

D2 Modulation::phase(double w0, double tau) const {
  // w = w0 (1 + c sum b sin(W tau + p)) -> phi = w0 tau + w0 c sum b (cos p - cos(W tau + p)) / W.
  D2 r{w0 * tau, w0, 0.0};
  for (int i = 0; i < 3; ++i) {
    const double x = c_w[i] * tau + c_ph[i], k = w0 * cadence * kUnitRms;
    r.v += k * (std::cos(c_ph[i]) - std::cos(x)) / c_w[i];
    r.d += k * std::sin(x);
    r.dd += k * c_w[i] * std::cos(x);
  }
  return r;
}

D2 Modulation::gain(double tau) const {
  D2 s{1.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    const double x = a_w[i] * tau + a_ph[i], k = amplitude * kUnitRms;
    s.v += k * std::sin(x);
    s.d += k * a_w[i] * std::cos(x);
    s.dd -= k * a_w[i] * a_w[i] * std::sin(x);
  }
  const D2 lin{1.0 + drift * (2.0 * tau / T - 1.0), 2.0 * drift / T, 0.0};
  return mul(lin, s);
}

D2 sine_of_phase(double A, double k, const D2& ph, double phi0) {
  const double x = k * ph.v + phi0, s = std::sin(x), c = std::cos(x);
  return {A * s, A * c * k * ph.d, A * (c * k * ph.dd - s * k * k * ph.d * ph.d)};
}

namespace {
/// Where the stride is: v in [0, 1) across the swing (v < 0 in the stance) and dv/dphase.
double swing_position(double d, double stride_phase, double* dv_dphase) {
  const double u = stride_phase / (2.0 * kPi) - std::floor(stride_phase / (2.0 * kPi));
  *dv_dphase = 1.0 / (2.0 * kPi * (1.0 - d));
  return (u - d) / (1.0 - d);
}
}  // namespace

D2 foot_swing(double A, double d, const D2& ph) {
  double dv = 0.0;
  const double v = swing_position(d, ph.v, &dv);
  if (v <= 0.0) return {};
  const double s = std::sin(kPi * v), c = std::cos(kPi * v);
  const double g = 2.0 * s * s * s * c, g1 = 2.0 * kPi * (3.0 * s * s * c * c - s * s * s * s),
               g2 = 2.0 * kPi * kPi * (6.0 * s * c * c * c - 10.0 * s * s * s * c);
  const double vd = dv * ph.d, vdd = dv * ph.dd;
  return {A * g, A * g1 * vd, A * (g2 * vd * vd + g1 * vdd)};
}

Vec3 foot_swing_acc(double fwd, double up, double d, double stride_phase) {
  double dv = 0.0;
  const double v = swing_position(d, stride_phase, &dv);
  if (v <= 0.0) return Vec3::Zero();
  return Vec3(fwd * std::sin(2.0 * kPi * v), 0.0, up * std::sin(4.0 * kPi * v));
}

}  // namespace imubench::synth
