// The environment stage (docs/synth.md, "Pipeline"): the ideal physical inputs of the triads at
// each instant. Gravity and the earth field are rotated into the body frame through q_eb, so the
// accelerometer and magnetometer agree with the gyro's attitude; disturbance events add an
// earth-fixed or a body-fixed field; the true temperature follows a self-heating curve, a random
// walk and a session ramp.
#include <cmath>

#include "algorithms/core/conventions.hpp"
#include "synth/stages.hpp"

namespace imubench::synth {

double EnvironmentStage::Disturbance::weight(double t) const {
  if (t <= t0 || t >= t1) return 0.0;
  const double a = std::min(t - t0, t1 - t);
  if (onset <= 0.0 || a >= onset) return 1.0;
  return 0.5 * (1.0 - std::cos(kPi * a / onset));
}

EnvironmentStage::EnvironmentStage(const Frame& f) {
  const Params& P = f.P;
  // Temperature curve parameters (stream TEMP, sequential draws at component 0).
  SeqRng trng(derive(f.stream_seed, kTemp));
  ambient_ = draw(trng, P.temp.ambient_c);
  heat_ = draw(trng, P.temp.self_heat_c);
  heat_tau_ = draw(trng, P.temp.self_heat_tau_s);
  power_on_ = draw(trng, P.temp.since_power_on_s);
  // Magnetic disturbance events: a Poisson process (stream DISTURB).
  if (P.mag.dist_rate_per_min > 0.0) {
    SeqRng dr(derive(f.stream_seed, kDisturb));
    double t = 0.0;
    const double rate = P.mag.dist_rate_per_min / 60.0;
    for (;;) {
      t += -std::log(dr.uniform()) / rate;
      if (t >= f.duration) break;
      const double len = draw(dr, P.mag.dist_s), mag = draw(dr, P.mag.dist_ut);
      const Vec3 dir = random_unit(dr);
      const bool body = dr.uniform() < P.mag.dist_body_prob;
      events_.push_back(Disturbance{t, t + len, P.mag.dist_onset_s, mag * dir, body});
    }
  }
}

void EnvironmentStage::run(Frame& f, std::size_t k0, std::size_t k1) {
  const Params& P = f.P;
  const Vec3 g_e = P.earth.g_e(), m_e = P.earth.m_e();
  const std::vector<double>& te = f.eval_t();
  const CounterRng temp_rng(derive(f.stream_seed, kTemp));
  const double sqdt = std::sqrt(f.dt);
  Truth& T = f.T;
  for (std::size_t k = k0; k < k1; ++k) {
    const double t = te[k];
    const Quat qc = T.q_eb[k].conjugate();
    T.f_b[k] = qc * (T.acc_lin_e[k] - g_e);
    Vec3 de = Vec3::Zero(), db = Vec3::Zero();
    bool disturbed = false;
    for (const Disturbance& e : events_) {
      const double w = e.weight(t);
      if (w > 0.0) {
        disturbed = true;
        (e.body ? db : de) += w * e.d;
      }
    }
    T.m_b[k] = qc * (m_e + de) + db;
    T.mag_disturbed[k] = disturbed ? 1 : 0;
    if (k > 0 && P.temp.rw_c_rts > 0.0) temp_rw_ += P.temp.rw_c_rts * sqdt * temp_rng.normal(k, 1);
    T.temp_true_c[k] = ambient_ + heat_ * (1.0 - std::exp(-(t + power_on_) / heat_tau_)) + temp_rw_ +
                       (f.duration > 0.0 ? P.temp.ramp_c * t / f.duration : 0.0);
  }
}

}  // namespace imubench::synth
