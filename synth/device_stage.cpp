// The device stage (docs/synth.md, "Error model"): each triad's reading
//   y = S T M (W u + h) + b0 + beta(t) + n [+ G f_b],  beta = random walk + Gauss-Markov + c1 dT + c2 dT^2,
// then saturation and quantization (TriadDevice::output), and the temperature channel.
#include <cmath>

#include "synth/stages.hpp"

namespace imubench::synth {

DeviceStage::DeviceStage(const Frame& f, std::uint64_t model_seed, bool nominal)
    : dev_{draw_device(f.P.acc, derive(model_seed, kModelAcc), nominal, f.fs, f.P.counts),
           draw_device(f.P.gyr, derive(model_seed, kModelGyr), nominal, f.fs, f.P.counts),
           draw_device(f.P.mag, derive(model_seed, kModelMag), nominal, f.fs, f.P.counts)},
      temp_rng_(derive(f.stream_seed, kTemp)) {
  const std::uint64_t s = f.stream_seed;
  for (int j = 0; j < 3; ++j) {
    bias_rng_[j] = CounterRng(derive(s, kBiasAcc + std::uint64_t(j)));
    for (int i = 0; i < 3; ++i) noise_[3 * j + i] = CounterRng(derive(s, kNoiseAcc + std::uint64_t(3 * j + i)));
    // Gauss-Markov starts stationary, N(0, sigma_b^2) (component 6 + axis at index 0).
    phi_gm_[j] = std::exp(-f.dt / dev_[j].tau_gm);
    if (dev_[j].sigma_gm > 0.0)
      for (int i = 0; i < 3; ++i) gm_[j][i] = dev_[j].sigma_gm * bias_rng_[j].normal(0, std::uint32_t(6 + i));
  }
  if (f.P.daily.snr_db && f.P.scenario == "daily_activity") set_snr_noise(f);
}

/// snr_db: per-axis white sd so that 20 log10(rms_active(ideal - rest mean) / sigma) = snr_db (acc
/// and gyr), from a pre-pass over the ideal signal on the sampling grid.
void DeviceStage::set_snr_noise(const Frame& f) {
  const Vec3 g_e = f.P.earth.g_e();
  Vec3 sum[2] = {Vec3::Zero(), Vec3::Zero()}, ss[2] = {Vec3::Zero(), Vec3::Zero()};
  std::vector<Vec3> ideal[2] = {std::vector<Vec3>(f.n), std::vector<Vec3>(f.n)};
  std::vector<std::uint8_t> on(f.n);
  std::size_t n_rest = 0;
  MotionSample ms;
  for (std::size_t k = 0; k < f.n; ++k) {
    f.motion.eval(double(k) * f.dt, ms);
    ideal[0][k] = ms.q.conjugate() * (ms.a_e - g_e);
    ideal[1][k] = ms.w;
    on[k] = ms.active;
    if (!ms.active) {
      ++n_rest;
      for (int j = 0; j < 2; ++j) sum[j] += ideal[j][k];
    }
  }
  for (int j = 0; j < 2; ++j) {
    const Vec3 mean = n_rest ? Vec3(sum[j] / double(n_rest)) : Vec3::Zero();
    std::size_t n_act = 0;
    for (std::size_t k = 0; k < f.n; ++k)
      if (on[k]) {
        ++n_act;
        ss[j] += (ideal[j][k] - mean).cwiseAbs2();
      }
    if (n_act) dev_[j].sigma = (ss[j] / double(n_act)).cwiseSqrt() / std::pow(10.0, *f.P.daily.snr_db / 20.0);
  }
}

void DeviceStage::run(Frame& f, std::size_t k0, std::size_t k1) {
  const double sqdt = std::sqrt(f.dt);
  const TempParams& tp = f.P.temp;
  for (std::size_t k = k0; k < k1; ++k) {
    sample(f, k, sqdt);
    double Tm = f.T.temp_true_c[k] + (tp.noise_c > 0.0 ? tp.noise_c * temp_rng_.normal(k, 2) : 0.0);
    if (tp.lsb_c > 0.0) Tm = tp.lsb_c * std::floor(Tm / tp.lsb_c + 0.5);
    f.S.temp_c[k] = Tm;
  }
}

void DeviceStage::sample(Frame& f, std::size_t k, double sqdt) {
  Truth& T = f.T;
  const double dT = T.temp_true_c[k] - f.P.temp.ref_c;
  const Vec3 u[3] = {T.f_b[k], T.omega_b[k], T.m_b[k]};
  // This sample's normals, transformed as one batch (the central AS241 branch vectorizes); the
  // same uniforms and the same arithmetic as one at a time, so the same bits.
  double ub[27], zb[27];
  int nb = 0;
  for (int j = 0; j < 3; ++j) {
    const TriadDevice& d = dev_[j];
    if (k > 0 && d.K_rw > 0.0)
      for (int i = 0; i < 3; ++i) ub[nb++] = bias_rng_[j].uniform(k, std::uint32_t(i));
    if (k > 0 && d.sigma_gm > 0.0)
      for (int i = 0; i < 3; ++i) ub[nb++] = bias_rng_[j].uniform(k, std::uint32_t(3 + i));
    for (int i = 0; i < 3; ++i)
      if (d.sigma[i] > 0.0) ub[nb++] = noise_[3 * j + i].uniform(k, 0);
  }
  normal_quantile_n(ub, zb, nb);
  int ib = 0;
  Vec3 y[3];
  bool sat = false;
  std::vector<Vec3>* bias[3] = {&T.bias_acc, &T.bias_gyr, &T.bias_mag};
  for (int j = 0; j < 3; ++j) {
    const TriadDevice& d = dev_[j];
    if (k > 0 && d.K_rw > 0.0)
      for (int i = 0; i < 3; ++i) rw_[j][i] += d.K_rw * sqdt * zb[ib++];
    if (k > 0 && d.sigma_gm > 0.0)
      for (int i = 0; i < 3; ++i) gm_[j][i] = phi_gm_[j] * gm_[j][i] + d.sigma_gm * std::sqrt(1.0 - phi_gm_[j] * phi_gm_[j]) * zb[ib++];
    Vec3 beta = rw_[j] + gm_[j] + d.c1 * dT;
    if (d.c2 != 0.0) beta.array() += d.c2 * dT * dT;
    Vec3 yp = d.STM * (d.W * u[j] + d.h) + d.b0 + beta;
    if (j == 1 && d.G(0, 0) != 0.0) yp += d.G * u[0];
    for (int i = 0; i < 3; ++i)
      if (d.sigma[i] > 0.0) yp[i] += d.sigma[i] * zb[ib++];
    sat = d.output(yp, y[j]) || sat;
    (*bias[j])[k] = d.out_bias(d.b0 + beta + (j == 2 ? Vec3(d.STM * d.h) : Vec3::Zero()));
  }
  f.S.acc_b[k] = y[0];
  f.S.gyr_b[k] = y[1];
  f.S.mag_b[k] = y[2];
  T.saturated[k] = sat ? 1 : 0;
}

void DeviceStage::write_models(Truth& T) const {
  T.acc = dev_[0].model;
  T.gyr = dev_[1].model;
  T.mag = dev_[2].model;
  T.iron.soft_w = dev_[2].W;
  T.iron.hard_h_ut = dev_[2].h;
}

}  // namespace imubench::synth
