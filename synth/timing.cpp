// The timing stage (docs/synth.md, "Pipeline"): the sampling instants (grid + truncated jitter),
// then the samples a real logger or a calibration-coverage test would lose — drop bursts of
// geometric length and the caps of the sphere left uncovered — removed from every column alike.
#include <algorithm>
#include <cmath>

#include "synth/columns.hpp"
#include "synth/stages.hpp"

namespace imubench::synth {

void run_clock(Frame& f, std::size_t k0, std::size_t k1) {
  const TimingParams& tp = f.P.timing;
  const CounterRng jit_rng(derive(f.stream_seed, kJitter));
  const double jmax = 0.45 / f.fs;
  for (std::size_t k = k0; k < k1; ++k) {
    double t_grid = double(k) * f.dt, jit = 0.0;
    if (tp.jitter_s > 0.0) {
      std::uint32_t comp = 0;
      do jit = tp.jitter_s * jit_rng.normal(k, comp++);
      while (std::fabs(jit) > jmax && comp < 16);
      jit = std::clamp(jit, -jmax, jmax);
    }
    f.S.t_s[k] = t_grid + jit;
    if (!f.grid_t.empty()) f.grid_t[k] = t_grid;  // timestamp jitter: sampled on the grid
  }
}

TimingStage::TimingStage(const Frame& f, std::uint64_t holes_seed) : drop_rng_(derive(f.stream_seed, kDrop)) {
  const Params& P = f.P;
  // Holes on the sphere (stream HOLES, shared by a trial's sets).
  for (const Hole& h : P.calib.holes)
    caps_.push_back({Vec3(std::sin(h.theta_rad) * std::cos(h.phi_rad), std::sin(h.theta_rad) * std::sin(h.phi_rad), std::cos(h.theta_rad)),
                     std::cos(h.half_angle_rad)});
  if (P.scenario == "calib_sphere" && P.calib.random_holes > 0) {
    SeqRng hr(holes_seed);
    for (long i = 0; i < P.calib.random_holes; ++i) {
      const Vec3 c = random_unit(hr);
      caps_.push_back({c, std::cos(draw(hr, P.calib.hole_half_angle))});
    }
  }
  const bool may_drop = P.timing.drop_prob > 0.0 || (!caps_.empty() && P.calib.hole_remove);
  keep_.assign(may_drop ? f.n : 0, 1);
  drop_q_ = P.timing.drop_burst_mean > 1.0 ? 1.0 / P.timing.drop_burst_mean : 1.0;
}

void TimingStage::run(Frame& f, std::size_t k0, std::size_t k1) {
  const Params& P = f.P;
  for (std::size_t k = k0; k < k1; ++k) {
    // Drops: bursts of geometric length (stream DROP).
    if (P.timing.drop_prob > 0.0) {
      if (drop_left_ == 0 && drop_rng_.uniform(k, 0) < P.timing.drop_prob) {
        std::uint64_t len = 1;
        if (drop_q_ < 1.0) len = 1 + std::uint64_t(std::floor(std::log(drop_rng_.uniform(k, 1)) / std::log(1.0 - drop_q_)));
        drop_left_ = len;
      }
      if (drop_left_ > 0) {
        keep_[k] = 0;
        --drop_left_;
      }
    }
    if (caps_.empty()) continue;
    const Vec3 dir = (P.calib.hole_ref_mag ? f.T.m_b[k] : f.T.f_b[k]).normalized();
    for (const auto& [c, cosh] : caps_)
      if (dir.dot(c) >= cosh) {
        if (P.calib.hole_remove)
          keep_[k] = 0;
        else if (f.labelled)
          f.S.label[k] = "hole";
      }
  }
}

void TimingStage::finish(Frame& f) {
  if (!keep_.empty()) compact(f);
  index_events(f);
}

/// Dropped (and hole) samples leave the series and the truth alike.
void TimingStage::compact(Frame& f) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < f.n; ++k) {
    if (!keep_[k]) continue;
    if (n != k) {
      for_each_column(f.S, f.T, [&](const ColumnInfo&, auto& v) {
        if (!v.empty()) v[n] = std::move(v[k]);
      });
      if (!f.grid_t.empty()) f.grid_t[n] = f.grid_t[k];
    }
    ++n;
  }
  if (n == f.n) return;
  for_each_column(f.S, f.T, [&](const ColumnInfo&, auto& v) {
    if (!v.empty()) v.resize(n);
  });
  if (!f.grid_t.empty()) f.grid_t.resize(n);
}

/// The motion's timed segments, poses and turns as index spans of the kept samples.
void TimingStage::index_events(Frame& f) const {
  const std::vector<double>& kept_t = f.eval_t();
  auto index_of = [&](double t) { return std::size_t(std::lower_bound(kept_t.begin(), kept_t.end(), t - 1e-12) - kept_t.begin()); };
  Truth& T = f.T;
  const Vec3 g_e = f.P.earth.g_e(), m_e = f.P.earth.m_e();
  for (const auto& sg : f.motion.segments) {
    const std::size_t a = index_of(sg.t0), b = index_of(sg.t1);
    if (b > a) T.segments.push_back(Segment{a, b, sg.activity});
  }
  for (const auto& p : f.motion.poses) {
    Pose pose;
    pose.start = index_of(p.t0);
    pose.end = index_of(p.t1);
    pose.q_eb = p.q;
    pose.g_b = p.q.conjugate() * Vec3(-g_e);
    pose.m_b = p.q.conjugate() * m_e;
    pose.label = p.label;
    T.poses.push_back(pose);
  }
  SeqRng turn_err(derive(f.stream_seed, kTurnErr));
  for (const auto& tr : f.motion.turns) {
    Turn turn;
    turn.start = index_of(tr.t0);
    turn.end = index_of(tr.t1);
    turn.axis_b = tr.axis_b;
    turn.angle_rad = tr.angle;
    turn.told_rad = tr.angle + f.P.calib.turn_angle_err * turn_err.normal();
    turn.label = tr.label;
    T.turns.push_back(turn);
  }
}

}  // namespace imubench::synth
