// Scenario: config -> resolved Params; generate(): the stages of stages.hpp (clock, motion,
// environment, device, timing) over the columns of columns.hpp -> ImuSeries with full Truth
// (docs/synth.md). RECONSTRUCTION: the thesis's generator was never published.
#include "synth/synth.hpp"

#include <algorithm>

#include "synth/columns.hpp"
#include "synth/stages.hpp"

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

Frame make_frame(const Params& P, const Motion& motion, std::uint64_t stream_seed, ImuSeries& S) {
  // Calibration sessions and replayed trajectories have their own length.
  const double duration = motion.natural_duration > 0.0 ? motion.natural_duration : P.duration_s;
  const double fs = P.fs_hz;
  const std::size_t n = std::size_t(std::llround(duration * fs));
  Truth& T = S.truth ? *S.truth : S.truth.emplace();
  Frame f{P, motion, stream_seed, duration, fs, 1.0 / fs, n, P.is_calibration(), S, T, {}};
  S.fs_hz = fs;
  S.units.acc = S.units.gyr = S.units.mag = P.counts ? TriadUnits::counts : TriadUnits::si;
  S.has_mag = true;
  S.source = "synth:" + P.scenario;
  for_each_column(S, T, [&](const ColumnInfo& c, auto& v) {
    const bool present = c.presence == Presence::always || (c.presence == Presence::labelled && f.labelled) ||
                         (c.presence == Presence::angle && motion.has_angle);
    if (present)
      v.resize(n);
    else
      v.clear();
  });
  T.segments.clear();
  T.poses.clear();
  T.turns.clear();
  if (P.timing.jitter_timestamp) f.grid_t.resize(n);
  return f;
}

void run_motion(Frame& f, std::size_t k0, std::size_t k1) {
  const std::vector<double>& te = f.eval_t();
  Truth& T = f.T;
  const bool angle = f.motion.has_angle;
  MotionSample ms;
  for (std::size_t k = k0; k < k1; ++k) {
    f.motion.eval(te[k], ms);
    T.q_eb[k] = ms.q;
    T.omega_b[k] = ms.w;
    T.acc_lin_e[k] = ms.a_e;
    if (angle) {
      T.angle_rad[k] = ms.angle;
      T.angle_rate_rad_s[k] = ms.rate;
    }
    T.active[k] = ms.active;
    T.intensity[k] = ms.intensity;
    T.activity[k] = ms.activity;
    if (f.labelled) f.S.label[k] = ms.label ? ms.label : "";
  }
}

namespace {

std::shared_ptr<Motion> make_motion(const Params& P, const Seeds& s) {
  if (P.scenario == "limb_pitch") return make_limb_pitch(P, s);
  if (P.scenario == "daily_activity") return make_daily_activity(P, s);
  if (P.scenario == "random_rotation_3d") return make_random_rotation(P, s);
  if (P.scenario == "replay") return make_replay(P, s);
  return make_calibration(P, s);
}

/// The seeds of one series: its streams, its device, and the trial's sphere holes.
struct SeriesSeeds {
  std::uint64_t stream, model, holes;
  bool nominal;
};

/// Writes one series into S, reusing its buffers' capacity (the engine keeps one per thread, so a
/// trial costs no page faults); every per-sample field is overwritten.
void generate_one(const Params& P, const SeriesSeeds& seeds, std::size_t chunk, std::shared_ptr<const Trajectory>* traj_out, ImuSeries& S) {
  const std::uint64_t s = seeds.stream;
  const Seeds streams{derive(s, kScript), derive(s, kShape), derive(s, kPlacement), derive(s, kVariation)};
  const std::shared_ptr<Motion> motion = make_motion(P, streams);
  if (traj_out) *traj_out = motion;
  Frame f = make_frame(P, *motion, s, S);
  EnvironmentStage environment(f);
  DeviceStage device(f, seeds.model, seeds.nominal);
  TimingStage timing(f, seeds.holes);
  if (chunk == 0) chunk = f.n > 0 ? f.n : 1;
  for (std::size_t c0 = 0; c0 < f.n; c0 += chunk) {
    const std::size_t c1 = std::min(f.n, c0 + chunk);
    run_clock(f, c0, c1);
    run_motion(f, c0, c1);
    environment.run(f, c0, c1);
    device.run(f, c0, c1);
    timing.run(f, c0, c1);
  }
  device.write_models(f.T);
  f.T.earth = P.earth;
  f.T.data_seed = s;
  timing.finish(f);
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
      const SeriesSeeds seeds{derive(trial_seed, kSetBase + std::uint64_t(k)), model_seed, derive(trial_seed, kHoles), nominal};
      generate_one(P, seeds, chunk, &traj, R.sets[std::size_t(k)]);
      if (k == 0) R.trajectory = traj;
    }
    R.series = R.sets.front();
  } else {
    R.sets.clear();
    generate_one(P, SeriesSeeds{trial_seed, model_seed, derive(trial_seed, kHoles), nominal}, chunk, &R.trajectory, R.series);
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
