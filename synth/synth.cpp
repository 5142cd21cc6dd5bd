// Scenario: config -> resolved Params; generate(): Trajectory -> ideal readings -> Corruptor per
// triad -> Sampler (jitter, drops, holes) -> ImuSeries with full Truth (spec-synth §1, §2.2).
// RECONSTRUCTION: the thesis's generator was never published.
#include "synth/synth.hpp"

#include <algorithm>
#include <sstream>

#include "algorithms/core/conventions.hpp"
#include "synth/device.hpp"
#include "synth/motion.hpp"
#include "synth/params.hpp"

namespace imubench::synth {

struct Scenario::Impl {
  Params P;
  toml::table resolved;
};

Scenario::Scenario(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

Scenario Scenario::from_toml(const toml::table& source, const toml::table* synth, const std::string& origin) {
  auto impl = std::make_shared<Impl>();
  cfg::Context ctx;
  impl->P = read_params(&source, synth, origin, ctx);
  impl->resolved = std::move(ctx.resolved);
  return Scenario(impl);
}

const std::string& Scenario::name() const { return impl_->P.scenario; }
double Scenario::fs_hz() const { return impl_->P.fs_hz; }
toml::table Scenario::resolved() const { return impl_->resolved; }
const std::string& Scenario::preset() const { return impl_->P.preset; }

std::vector<KeyDoc> list_keys() {
  std::vector<KeyDoc> docs;
  cfg::Context ctx;
  ctx.docs = &docs;
  (void)read_params(nullptr, nullptr, "list", ctx);
  return docs;
}

namespace {

struct DistEvent {
  double t0, t1, on;
  Vec3 d;
  bool body;
  double weight(double t) const {
    if (t <= t0 || t >= t1) return 0.0;
    const double a = std::min(t - t0, t1 - t);
    if (on <= 0.0 || a >= on) return 1.0;
    return 0.5 * (1.0 - std::cos(kPi * a / on));
  }
};

std::shared_ptr<Motion> make_motion(const Params& P, const Seeds& s) {
  if (P.scenario == "limb_pitch") return make_limb_pitch(P, s);
  if (P.scenario == "daily_activity") return make_daily_activity(P, s);
  if (P.scenario == "random_rotation_3d") return make_random_rotation(P, s);
  return make_calibration(P, s);
}

/// Sequential state carried across chunks (bias walks, Gauss-Markov, temperature, drop bursts).
struct SeqState {
  Vec3 rw[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Vec3 gm[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double temp_rw = 0.0;
  std::uint64_t drop_left = 0;
};

/// Writes one series into S, reusing its buffers' capacity (the engine keeps one per thread, so a
/// trial costs no page faults); every per-sample field is overwritten.
void generate_one(const Params& P, std::uint64_t stream_seed, std::uint64_t model_seed, bool nominal,
                  std::uint64_t holes_seed, std::size_t chunk, std::shared_ptr<const Trajectory>* traj_out, ImuSeries& S) {
  const Seeds seeds{derive(stream_seed, kScript), derive(stream_seed, kShape), derive(stream_seed, kPlacement)};
  const std::shared_ptr<Motion> motion = make_motion(P, seeds);
  if (traj_out) *traj_out = motion;
  const double duration = P.is_calibration() ? motion->natural_duration : P.duration_s;
  const double fs = P.fs_hz, dt = 1.0 / fs;
  const std::size_t N = std::size_t(std::llround(duration * fs));

  TriadDevice dev[3] = {draw_device(P.acc, derive(model_seed, kModelAcc), nominal, fs, P.counts),
                        draw_device(P.gyr, derive(model_seed, kModelGyr), nominal, fs, P.counts),
                        draw_device(P.mag, derive(model_seed, kModelMag), nominal, fs, P.counts)};
  const Earth& E = P.earth;
  const Vec3 g_e = E.g_e(), m_e = E.m_e();

  // Temperature curve parameters (stream TEMP, sequential draws at component 0).
  SeqRng trng(derive(stream_seed, kTemp));
  const double T_amb = draw(trng, P.temp.ambient_c), T_heat = draw(trng, P.temp.self_heat_c),
               T_tau = draw(trng, P.temp.self_heat_tau_s), T_on = draw(trng, P.temp.since_power_on_s);
  const CounterRng temp_rng(derive(stream_seed, kTemp));

  // Magnetic disturbance events: a Poisson process (stream DISTURB).
  std::vector<DistEvent> events;
  if (P.mag.dist_rate_per_min > 0.0) {
    SeqRng dr(derive(stream_seed, kDisturb));
    double t = 0.0;
    const double rate = P.mag.dist_rate_per_min / 60.0;
    for (;;) {
      t += -std::log(dr.uniform()) / rate;
      if (t >= duration) break;
      const double len = draw(dr, P.mag.dist_s), mag = draw(dr, P.mag.dist_ut);
      const Vec3 dir = random_unit(dr);
      const bool body = dr.uniform() < P.mag.dist_body_prob;
      events.push_back(DistEvent{t, t + len, P.mag.dist_onset_s, mag * dir, body});
    }
  }

  // Holes on the sphere (stream HOLES, shared by a trial's sets).
  std::vector<std::pair<Vec3, double>> caps;
  for (const Hole& h : P.calib.holes)
    caps.push_back({Vec3(std::sin(h.theta_rad) * std::cos(h.phi_rad), std::sin(h.theta_rad) * std::sin(h.phi_rad),
                         std::cos(h.theta_rad)),
                    std::cos(h.half_angle_rad)});
  if (P.scenario == "calib_sphere" && P.calib.random_holes > 0) {
    SeqRng hr(holes_seed);
    for (long i = 0; i < P.calib.random_holes; ++i) {
      const Vec3 c = random_unit(hr);
      caps.push_back({c, std::cos(draw(hr, P.calib.hole_half_angle))});
    }
  }

  const CounterRng noise[9] = {
      CounterRng(derive(stream_seed, kNoiseAcc + 0)), CounterRng(derive(stream_seed, kNoiseAcc + 1)),
      CounterRng(derive(stream_seed, kNoiseAcc + 2)), CounterRng(derive(stream_seed, kNoiseGyr + 0)),
      CounterRng(derive(stream_seed, kNoiseGyr + 1)), CounterRng(derive(stream_seed, kNoiseGyr + 2)),
      CounterRng(derive(stream_seed, kNoiseMag + 0)), CounterRng(derive(stream_seed, kNoiseMag + 1)),
      CounterRng(derive(stream_seed, kNoiseMag + 2))};
  const CounterRng bias_rng[3] = {CounterRng(derive(stream_seed, kBiasAcc)), CounterRng(derive(stream_seed, kBiasGyr)),
                                  CounterRng(derive(stream_seed, kBiasMag))};
  const CounterRng jit_rng(derive(stream_seed, kJitter)), drop_rng(derive(stream_seed, kDrop));

  S.fs_hz = fs;
  S.units.acc = S.units.gyr = S.units.mag = P.counts ? TriadUnits::counts : TriadUnits::si;
  S.has_mag = true;
  S.source = "synth:" + P.scenario;
  S.t_s.resize(N);
  S.acc_b.resize(N);
  S.gyr_b.resize(N);
  S.mag_b.resize(N);
  S.temp_c.resize(N);
  const bool labelled = P.is_calibration();
  if (labelled) S.label.resize(N);
  else S.label.clear();
  Truth& T = S.truth ? *S.truth : S.truth.emplace();
  T.segments.clear();
  T.poses.clear();
  T.turns.clear();
  if (!motion->has_angle) {
    T.angle_rad.clear();
    T.angle_rate_rad_s.clear();
  }
  T.q_eb.resize(N);
  T.omega_b.resize(N);
  T.f_b.resize(N);
  T.m_b.resize(N);
  T.acc_lin_e.resize(N);
  if (motion->has_angle) {
    T.angle_rad.resize(N);
    T.angle_rate_rad_s.resize(N);
  }
  T.active.resize(N);
  T.intensity.resize(N);
  T.activity.resize(N);
  T.mag_disturbed.resize(N);
  T.saturated.resize(N);
  T.bias_acc.resize(N);
  T.bias_gyr.resize(N);
  T.bias_mag.resize(N);
  T.temp_true_c.resize(N);
  // Only drops, holes and timestamp jitter need these side buffers.
  const bool may_drop = P.timing.drop_prob > 0.0 || (!caps.empty() && P.calib.hole_remove);
  std::vector<std::uint8_t> keep(may_drop ? N : 0, 1);
  std::vector<double> t_eval(P.timing.jitter_timestamp ? N : 0);

  // Sequential terms: Gauss-Markov starts stationary, N(0, σ_b²) (component 6 + axis at index 0).
  SeqState st;
  double phi_gm[3];
  for (int j = 0; j < 3; ++j) {
    phi_gm[j] = std::exp(-dt / dev[j].tau_gm);
    if (dev[j].sigma_gm > 0.0)
      for (int i = 0; i < 3; ++i) st.gm[j][i] = dev[j].sigma_gm * bias_rng[j].normal(0, std::uint32_t(6 + i));
  }
  const double sqdt = std::sqrt(dt);
  const double jmax = 0.45 / fs;
  const double drop_q = P.timing.drop_burst_mean > 1.0 ? 1.0 / P.timing.drop_burst_mean : 1.0;

  MotionSample ms;
  if (P.daily.snr_db && P.scenario == "daily_activity") {
    // snr_db: per-axis white sd so that 20 log10(rms_active(ideal - rest mean) / sigma) = snr_db
    // (acc and gyr; a pre-pass over the ideal signal, so only SNR runs pay for it).
    Vec3 sum[2] = {Vec3::Zero(), Vec3::Zero()}, ss[2] = {Vec3::Zero(), Vec3::Zero()};
    std::vector<Vec3> ideal[2] = {std::vector<Vec3>(N), std::vector<Vec3>(N)};
    std::vector<std::uint8_t> on(N);
    std::size_t n_rest = 0, n_act = 0;
    for (std::size_t k = 0; k < N; ++k) {
      motion->eval(double(k) * dt, ms);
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
      n_act = 0;
      for (std::size_t k = 0; k < N; ++k)
        if (on[k]) {
          ++n_act;
          ss[j] += (ideal[j][k] - mean).cwiseAbs2();
        }
      if (n_act) dev[j].sigma = (ss[j] / double(n_act)).cwiseSqrt() / std::pow(10.0, *P.daily.snr_db / 20.0);
    }
  }
  if (chunk == 0) chunk = N > 0 ? N : 1;
  for (std::size_t c0 = 0; c0 < N; c0 += chunk) {
    const std::size_t c1 = std::min(N, c0 + chunk);
    for (std::size_t k = c0; k < c1; ++k) {
      double t_grid = double(k) * dt, jit = 0.0;
      if (P.timing.jitter_s > 0.0) {
        std::uint32_t comp = 0;
        do jit = P.timing.jitter_s * jit_rng.normal(k, comp++);
        while (std::fabs(jit) > jmax && comp < 16);
        jit = std::clamp(jit, -jmax, jmax);
      }
      const double te = P.timing.jitter_timestamp ? t_grid : t_grid + jit;
      S.t_s[k] = t_grid + jit;
      if (!t_eval.empty()) t_eval[k] = te;
      motion->eval(te, ms);
      const Quat qc = ms.q.conjugate();
      const Vec3 f_b = qc * (ms.a_e - g_e);
      Vec3 de = Vec3::Zero(), db = Vec3::Zero();
      bool disturbed = false;
      for (const DistEvent& e : events) {
        const double w = e.weight(te);
        if (w > 0.0) {
          disturbed = true;
          (e.body ? db : de) += w * e.d;
        }
      }
      const Vec3 m_b = qc * (m_e + de) + db;
      // Temperature: self-heating curve + random walk + session ramp.
      if (k > 0 && P.temp.rw_c_rts > 0.0) st.temp_rw += P.temp.rw_c_rts * sqdt * temp_rng.normal(k, 1);
      const double Ttrue = T_amb + T_heat * (1.0 - std::exp(-(te + T_on) / T_tau)) + st.temp_rw +
                           (duration > 0.0 ? P.temp.ramp_c * te / duration : 0.0);
      double Tm = Ttrue + (P.temp.noise_c > 0.0 ? P.temp.noise_c * temp_rng.normal(k, 2) : 0.0);
      if (P.temp.lsb_c > 0.0) Tm = P.temp.lsb_c * std::floor(Tm / P.temp.lsb_c + 0.5);
      const double dT = Ttrue - P.temp.ref_c;

      const Vec3 u[3] = {f_b, ms.w, m_b};
      Vec3 y[3];
      bool sat = false;
      // This sample's normals, transformed as one batch (the central AS241 branch vectorizes);
      // the same uniforms and the same arithmetic as one at a time, so the same bits.
      double ub[27], zb[27];
      int nb = 0;
      for (int j = 0; j < 3; ++j) {
        const TriadDevice& d = dev[j];
        if (k > 0 && d.K_rw > 0.0)
          for (int i = 0; i < 3; ++i) ub[nb++] = bias_rng[j].uniform(k, std::uint32_t(i));
        if (k > 0 && d.sigma_gm > 0.0)
          for (int i = 0; i < 3; ++i) ub[nb++] = bias_rng[j].uniform(k, std::uint32_t(3 + i));
        for (int i = 0; i < 3; ++i)
          if (d.sigma[i] > 0.0) ub[nb++] = noise[3 * j + i].uniform(k, 0);
      }
      normal_quantile_n(ub, zb, nb);
      int ib = 0;
      for (int j = 0; j < 3; ++j) {
        const TriadDevice& d = dev[j];
        if (k > 0 && d.K_rw > 0.0)
          for (int i = 0; i < 3; ++i) st.rw[j][i] += d.K_rw * sqdt * zb[ib++];
        if (k > 0 && d.sigma_gm > 0.0)
          for (int i = 0; i < 3; ++i)
            st.gm[j][i] = phi_gm[j] * st.gm[j][i] + d.sigma_gm * std::sqrt(1.0 - phi_gm[j] * phi_gm[j]) * zb[ib++];
        Vec3 beta = st.rw[j] + st.gm[j] + d.c1 * dT;
        if (d.c2 != 0.0) beta.array() += d.c2 * dT * dT;
        Vec3 yp = d.STM * (d.W * u[j] + d.h) + d.b0 + beta;
        if (j == 1 && d.G(0, 0) != 0.0) yp += d.G * f_b;
        for (int i = 0; i < 3; ++i)
          if (d.sigma[i] > 0.0) yp[i] += d.sigma[i] * zb[ib++];
        sat = d.output(yp, y[j]) || sat;
        const Vec3 bt = d.out_bias(d.b0 + beta + (j == 2 ? Vec3(d.STM * d.h) : Vec3::Zero()));
        (j == 0 ? T.bias_acc : j == 1 ? T.bias_gyr : T.bias_mag)[k] = bt;
      }
      S.acc_b[k] = y[0];
      S.gyr_b[k] = y[1];
      S.mag_b[k] = y[2];
      S.temp_c[k] = Tm;
      T.q_eb[k] = ms.q;
      T.omega_b[k] = ms.w;
      T.f_b[k] = f_b;
      T.m_b[k] = m_b;
      T.acc_lin_e[k] = ms.a_e;
      if (motion->has_angle) {
        T.angle_rad[k] = ms.angle;
        T.angle_rate_rad_s[k] = ms.rate;
      }
      T.active[k] = ms.active;
      T.intensity[k] = ms.intensity;
      T.activity[k] = ms.activity;
      T.mag_disturbed[k] = disturbed ? 1 : 0;
      T.saturated[k] = sat ? 1 : 0;
      T.temp_true_c[k] = Ttrue;
      if (labelled) S.label[k] = ms.label ? ms.label : "";
      // Drops: bursts of geometric length (stream DROP).
      if (P.timing.drop_prob > 0.0) {
        if (st.drop_left == 0 && drop_rng.uniform(k, 0) < P.timing.drop_prob) {
          std::uint64_t len = 1;
          if (drop_q < 1.0) len = 1 + std::uint64_t(std::floor(std::log(drop_rng.uniform(k, 1)) / std::log(1.0 - drop_q)));
          st.drop_left = len;
        }
        if (st.drop_left > 0) {
          keep[k] = 0;
          --st.drop_left;
        }
      }
      if (!caps.empty()) {
        const Vec3 dir = (P.calib.hole_ref_mag ? m_b : f_b).normalized();
        for (const auto& [c, cosh] : caps)
          if (dir.dot(c) >= cosh) {
            if (P.calib.hole_remove) keep[k] = 0;
            else if (labelled) S.label[k] = "hole";
          }
      }
    }
  }

  T.acc = dev[0].model;
  T.gyr = dev[1].model;
  T.mag = dev[2].model;
  T.iron.soft_w = dev[2].W;
  T.iron.hard_h_ut = dev[2].h;
  T.earth = E;
  T.data_seed = stream_seed;

  // Compaction: dropped (and hole) samples leave the series and the truth alike.
  std::size_t n = may_drop ? 0 : N;
  for (std::size_t k = 0; may_drop && k < N; ++k) {
    if (!keep[k]) continue;
    if (n != k) {
      S.t_s[n] = S.t_s[k];
      S.acc_b[n] = S.acc_b[k];
      S.gyr_b[n] = S.gyr_b[k];
      S.mag_b[n] = S.mag_b[k];
      S.temp_c[n] = S.temp_c[k];
      if (labelled) S.label[n] = std::move(S.label[k]);
      T.q_eb[n] = T.q_eb[k];
      T.omega_b[n] = T.omega_b[k];
      T.f_b[n] = T.f_b[k];
      T.m_b[n] = T.m_b[k];
      T.acc_lin_e[n] = T.acc_lin_e[k];
      if (motion->has_angle) {
        T.angle_rad[n] = T.angle_rad[k];
        T.angle_rate_rad_s[n] = T.angle_rate_rad_s[k];
      }
      T.active[n] = T.active[k];
      T.intensity[n] = T.intensity[k];
      T.activity[n] = T.activity[k];
      T.mag_disturbed[n] = T.mag_disturbed[k];
      T.saturated[n] = T.saturated[k];
      T.bias_acc[n] = T.bias_acc[k];
      T.bias_gyr[n] = T.bias_gyr[k];
      T.bias_mag[n] = T.bias_mag[k];
      T.temp_true_c[n] = T.temp_true_c[k];
    }
    if (!t_eval.empty()) t_eval[n] = t_eval[k];
    ++n;
  }
  if (n != N) {
    S.t_s.resize(n);
    S.acc_b.resize(n);
    S.gyr_b.resize(n);
    S.mag_b.resize(n);
    S.temp_c.resize(n);
    if (labelled) S.label.resize(n);
    for (auto* v : {&T.q_eb}) v->resize(n);
    for (auto* v : {&T.omega_b, &T.f_b, &T.m_b, &T.acc_lin_e, &T.bias_acc, &T.bias_gyr, &T.bias_mag}) v->resize(n);
    for (auto* v : {&T.angle_rad, &T.angle_rate_rad_s, &T.temp_true_c})
      if (!v->empty()) v->resize(n);
    for (auto* v : {&T.active, &T.intensity, &T.mag_disturbed, &T.saturated}) v->resize(n);
    T.activity.resize(n);
    if (!t_eval.empty()) t_eval.resize(n);
  }
  // Sampling instants of the kept samples (t_s itself unless timestamps were jittered).
  const std::vector<double>& kept_t = t_eval.empty() ? S.t_s : t_eval;
  auto index_of = [&](double t) { return std::size_t(std::lower_bound(kept_t.begin(), kept_t.end(), t - 1e-12) - kept_t.begin()); };
  for (const auto& sg : motion->segments) {
    const std::size_t a = index_of(sg.t0), b = index_of(sg.t1);
    if (b > a) T.segments.push_back(Segment{a, b, sg.activity});
  }
  for (const auto& p : motion->poses) {
    Pose pose;
    pose.start = index_of(p.t0);
    pose.end = index_of(p.t1);
    pose.q_eb = p.q;
    pose.g_b = p.q.conjugate() * Vec3(-g_e);
    pose.m_b = p.q.conjugate() * m_e;
    pose.label = p.label;
    T.poses.push_back(pose);
  }
  SeqRng turn_err(derive(stream_seed, kTurnErr));
  for (const auto& tr : motion->turns) {
    Turn turn;
    turn.start = index_of(tr.t0);
    turn.end = index_of(tr.t1);
    turn.axis_b = tr.axis_b;
    turn.angle_rad = tr.angle;
    turn.told_rad = tr.angle + P.calib.turn_angle_err * turn_err.normal();
    turn.label = tr.label;
    T.turns.push_back(turn);
  }
}

}  // namespace

void Scenario::generate_into(std::uint64_t trial_seed, std::uint64_t cell_seed, SynthResult& R, std::size_t chunk) const {
  const Params& P = impl_->P;
  const bool nominal = P.model_scope == "fixed";
  const std::uint64_t model_seed = P.model_scope == "cell" ? cell_seed : trial_seed;
  if (P.is_calibration()) {
    R.sets.resize(std::size_t(P.calib.sets));
    for (long k = 0; k < P.calib.sets; ++k) {
      std::shared_ptr<const Trajectory> traj;
      generate_one(P, derive(trial_seed, kSetBase + std::uint64_t(k)), model_seed, nominal, derive(trial_seed, kHoles), chunk,
                   &traj, R.sets[std::size_t(k)]);
      if (k == 0) R.trajectory = traj;
    }
    R.series = R.sets.front();
  } else {
    R.sets.clear();
    generate_one(P, trial_seed, model_seed, nominal, derive(trial_seed, kHoles), chunk, &R.trajectory, R.series);
  }
}

SynthResult Scenario::generate_chunked(std::uint64_t trial_seed, std::uint64_t cell_seed, std::size_t chunk) const {
  SynthResult R;
  generate_into(trial_seed, cell_seed, R, chunk);
  return R;
}

SynthResult Scenario::generate(std::uint64_t trial_seed, std::uint64_t cell_seed) const {
  return generate_chunked(trial_seed, cell_seed, 65536);
}

}  // namespace imubench::synth
