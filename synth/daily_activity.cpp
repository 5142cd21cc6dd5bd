// daily_activity (docs/synth.md): rest and activity bouts (walk, run, sit-stand, jump, lie-down,
// small in-place motion) on the trunk or the foot, a renewal process of random start, end and
// duration; optional stride-to-stride variation, drift and transitions (synth/gait.hpp).
// RECONSTRUCTION: the thesis states only "daily-life activities with random start, end and
// duration"; kinematics follow gait literature and the PyShoe foot recordings
// (results/synth/realism.md).
#include <algorithm>

#include "synth/gait.hpp"
#include "synth/motion.hpp"

namespace imubench::synth {

namespace {

// Elementary rotation axes: heading z, posture pitch y, posture roll x, oscillation roll x,
// oscillation pitch y, oscillation yaw z.
const Vec3 kAxes[6] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitX(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};

struct Bout {
  Activity type = Activity::rest;
  double t0 = 0, t1 = 0;  ///< span [t0, t1]
  double heading0 = 0;
  double f = 0;           ///< step / motion frequency
  double A[8] = {};       ///< amplitudes (type-specific)
  double ph[8] = {};      ///< phases
  double turn_t0 = 0, turn_T = 1, turn = 0;  ///< walk turn
  double T_move = 0, T_hold = 0;             ///< sit / lie phases
  double dir = 0;                            ///< small: horizontal axis angle
  double stance = 0;                         ///< foot: stance fraction of a stride (0: sinusoidal)
  Modulation mod;                            ///< walk, run, small: cadence and gain variation
  struct Jump {
    double t0, Tp, tf, Tl, v0;
  };
  std::vector<Jump> jumps;
};

D2 sine(double A, double w, double t, double phi) {
  const double s = std::sin(w * t + phi), c = std::cos(w * t + phi);
  return {A * s, A * w * c, -A * w * w * s};
}
/// Up over [a, a + T/2], down over [a + T/2, a + T]: 0 -> 1 -> 0, C^2.
D2 bump(double t, double a, double T) {
  if (t <= a + 0.5 * T) return ramp(t, a, 0.5 * T);
  D2 r = ramp(t, a + 0.5 * T, 0.5 * T);
  return {1.0 - r.v, -r.d, -r.dd};
}

class DailyActivity final : public Motion {
 public:
  DailyActivity(const Params& P, const Seeds& seeds) : p_(P.daily), g_(P.earth.gravity_m_s2) {
    SeqRng script(seeds.script), shape(seeds.shape), place(seeds.placement), vary(seeds.variation);
    const Vec3 mount_axis = random_unit(place);
    const double mount_angle = draw(place, p_.mount_tilt);
    q_mount_ = Quat(Eigen::AngleAxisd(mount_angle, mount_axis));
    heading_ = draw(script, p_.heading);
    double wsum = 0;
    for (double w : p_.weights) wsum += w;
    double t = draw(script, p_.first_rest_s);
    segments.push_back({0.0, std::min(t, P.duration_s), Activity::rest});
    double heading = heading_;
    for (long b = 0; b < p_.n_bouts_max && t < P.duration_s - 1.0; ++b) {
      double u = script.uniform() * wsum;
      int type = 0;
      while (type < 5 && u >= p_.weights[std::size_t(type)]) u -= p_.weights[std::size_t(type)], ++type;
      Bout bt = make_bout(type, t, P.duration_s - t, script, shape);
      add_variation(bt, vary);
      bt.heading0 = heading;
      if (bt.type == Activity::walk) heading += bt.turn;
      bouts_.push_back(bt);
      segments.push_back({bt.t0, bt.t1, bt.type});
      t = bt.t1;
      double gap = draw(script, p_.rest_gap_s);
      const bool straight = p_.transition_prob > 0.0 && vary.uniform() < p_.transition_prob;  // no rest before the next bout
      if (straight) gap = 0.0;
      if (t < P.duration_s && !straight) segments.push_back({t, std::min(P.duration_s, t + gap), Activity::rest});
      t += gap;
    }
  }

  void eval(double t, MotionSample& o) const override {
    double th[6] = {heading_, 0, 0, 0, 0, 0}, rt[6] = {0, 0, 0, 0, 0, 0};
    Vec3 a_h = Vec3::Zero();
    o.active = 0;
    o.activity = Activity::rest;
    auto it = std::upper_bound(bouts_.begin(), bouts_.end(), t, [](double x, const Bout& b) { return x < b.t0; });
    if (it != bouts_.begin()) {
      const Bout& b = *(it - 1);
      th[0] = b.heading0;
      if (t >= b.t1) {
        if (b.type == Activity::walk) th[0] += b.turn;
      } else {
        bout(b, t, th, rt, a_h, o);
      }
    }
    Quat q;
    Vec3 w;
    compose(Quat::Identity(), kAxes, th, rt, 6, q, w);
    o.q = q * q_mount_;
    o.w = q_mount_.conjugate() * w;
    const double c = std::cos(th[0]), s = std::sin(th[0]);
    o.a_e = Vec3(c * a_h.x() - s * a_h.y(), s * a_h.x() + c * a_h.y(), a_h.z());
    o.intensity = o.active;
  }

 private:
  Bout make_bout(int type, double t0, double left, SeqRng& sc, SeqRng& sh) const {
    Bout b;
    b.t0 = t0;
    for (double& x : b.ph) x = 2.0 * kPi * sh.uniform();
    switch (type) {
      case 0:
        return make_walk(b, left, sc, sh);
      case 1:
        return make_run(b, left, sc, sh);
      case 2:
      case 4:
        return make_posture(b, type == 2, left, sc, sh);
      case 3:
        return make_jump(b, left, sc, sh);
      default: return small_fallback(t0, left, sc, sh);
    }
  }

  Bout make_walk(Bout b, double left, SeqRng& sc, SeqRng& sh) const {
    b.type = Activity::walk;
    b.t1 = b.t0 + std::min(draw(sc, p_.walk_s), left);
    b.f = draw(sh, p_.walk_step_hz);
    if (p_.foot) {
      b.f = std::min(b.f, 2.0);
      const double wpk = draw(sh, p_.foot_walk_gyr), apk = draw(sh, p_.foot_walk_acc);
      b.A[0] = 0.6 * (apk - g_);  // forward
      b.A[1] = 0.0;
      b.A[2] = 0.8 * (apk - g_);   // vertical
      b.A[4] = wpk / (kPi * b.f);  // pitch swing at the stride frequency f/2
    } else {
      b.A[0] = draw(sh, p_.walk_acc_ap);
      b.A[1] = draw(sh, p_.walk_acc_ml);
      b.A[2] = draw(sh, p_.walk_acc_v);
      b.A[3] = draw(sh, p_.walk_roll);
      b.A[4] = draw(sh, p_.walk_pitch);
      b.A[5] = draw(sh, p_.walk_yaw);
    }
    const bool turn = sc.uniform() < p_.walk_turn_prob;
    const double ang = draw(sh, p_.walk_turn) * (sh.uniform() < 0.5 ? -1.0 : 1.0);
    const double T = draw(sh, p_.walk_turn_s);
    if (turn && b.t1 - b.t0 > T + 2 * p_.fade_s) {
      b.turn = ang;
      b.turn_T = T;
      b.turn_t0 = b.t0 + p_.fade_s + sh.uniform() * (b.t1 - b.t0 - T - 2 * p_.fade_s);
    }
    return b;
  }

  Bout make_run(Bout b, double left, SeqRng& sc, SeqRng& sh) const {
    b.type = Activity::run;
    b.t1 = b.t0 + std::min(draw(sc, p_.run_s), left);
    b.f = draw(sh, p_.run_step_hz);
    const double d = p_.run_stance;
    if (p_.foot) {
      b.f = std::min(b.f, 2.8);
      const double wpk = draw(sh, p_.foot_run_gyr), apk = draw(sh, p_.foot_run_acc);
      b.A[0] = 0.5 * (apk - g_);
      b.A[2] = (apk - g_) / (1.0 - 0.5 * d);
      b.A[4] = wpk / (kPi * b.f);
    } else {
      b.A[2] = (draw(sh, p_.run_peak) - g_) / (1.0 - 0.5 * d);
      b.A[0] = draw(sh, p_.run_acc_ap);
      b.A[1] = 2.0 * draw(sh, p_.walk_acc_ml);
      b.A[3] = 2.0 * draw(sh, p_.walk_roll);
      b.A[4] = 2.0 * draw(sh, p_.walk_pitch);
      b.A[5] = 2.0 * draw(sh, p_.walk_yaw);
    }
    return b;
  }

  Bout make_posture(Bout b, bool sit, double left, SeqRng& sc, SeqRng& sh) const {
    b.type = sit ? Activity::sit_stand : Activity::lie_down;
    b.T_move = draw(sc, sit ? p_.sit_move_s : p_.lie_move_s);
    b.T_hold = draw(sc, sit ? p_.sit_hold_s : p_.lie_hold_s);
    if (2 * b.T_move + b.T_hold > left) return small_fallback(b.t0, left, sc, sh);
    b.t1 = b.t0 + 2 * b.T_move + b.T_hold;
    if (sit) {
      b.A[0] = draw(sh, p_.sit_lean);
      b.A[1] = draw(sh, p_.sit_recline);
      b.A[2] = -draw(sh, p_.sit_drop_m);
    } else {
      b.A[0] = 0.0;
      b.A[1] = draw(sh, p_.lie_pitch);
      b.A[3] = draw(sh, p_.lie_roll);
      b.A[2] = draw(sh, p_.lie_drop_m);
    }
    return b;
  }

  Bout make_jump(Bout b, double left, SeqRng& sc, SeqRng& sh) const {
    b.type = Activity::jump;
    const long n = std::clamp(long(std::floor(sc.uniform(p_.jump_n.lo, p_.jump_n.hi + 1.0))), long(p_.jump_n.lo), long(p_.jump_n.hi));
    double t = b.t0;
    for (long i = 0; i < n; ++i) {
      Bout::Jump j{t, draw(sh, p_.jump_push_s), draw(sh, p_.jump_flight_s), draw(sh, p_.jump_land_s), 0.0};
      j.v0 = g_ * j.tf / 2.0;
      const double end = t + j.Tp + j.tf + j.Tl;
      if (end > b.t0 + left) break;
      b.jumps.push_back(j);
      t = end + (i + 1 < n ? draw(sc, p_.jump_pause_s) : 0.0);
    }
    if (b.jumps.empty()) return small_fallback(b.t0, left, sc, sh);
    const auto& last = b.jumps.back();
    b.t1 = last.t0 + last.Tp + last.tf + last.Tl;
    b.A[4] = draw(sh, p_.jump_pitch);
    return b;
  }

  Bout small_fallback(double t0, double left, SeqRng& sc, SeqRng& sh) const {
    Bout b;
    b.type = Activity::small;
    b.t0 = t0;
    b.t1 = t0 + std::min(draw(sc, p_.small_s), left);
    for (double& x : b.ph) x = 2.0 * kPi * sh.uniform();
    b.f = draw(sh, p_.small_hz);
    b.A[0] = draw(sh, p_.small_acc);
    b.A[3] = draw(sh, p_.small_sway);
    b.A[4] = draw(sh, p_.small_sway);
    b.dir = 2.0 * kPi * sh.uniform();
    return b;
  }

  /// Stream VARIATION: the bout's modulation and, at the foot, its stance fraction (no draw when off).
  void add_variation(Bout& b, SeqRng& vary) const {
    const bool gait = b.type == Activity::walk || b.type == Activity::run;
    if (!gait && b.type != Activity::small) return;
    b.mod = Modulation::draw_for(p_, b.f, b.t1 - b.t0, vary);
    const Range& stance = b.type == Activity::walk ? p_.foot_walk_stance : p_.foot_run_stance;
    if (gait && p_.foot && stance.hi > 0.0) {
      b.stance = draw(vary, stance);
      // The swing keeps the drawn foot gyro peak wpk = A4 pi f: |g'| <= 2 pi, v' = f / (2 (1 - d)).
      const double wpk = b.A[4] * kPi * b.f;
      b.A[4] = wpk / (2.0 * kPi * 0.5 * b.f / (1.0 - b.stance));
    }
  }
  static void add(double* th, double* rt, int j, const D2& x) {
    th[j] += x.v;
    rt[j] += x.d;
  }

  void bout(const Bout& b, double t, double* th, double* rt, Vec3& a, MotionSample& o) const {
    o.activity = b.type;
    o.active = t > b.t0 ? 1 : 0;
    switch (b.type) {
      case Activity::walk:
      case Activity::run:
        return gait(b, t, th, rt, a);
      case Activity::small:
        return small(b, t, th, rt, a);
      case Activity::sit_stand:
      case Activity::lie_down:
        return posture(b, t, th, rt, a, o);
      case Activity::jump:
        return jump(b, t, th, rt, a);
      default:
        return;
    }
  }

  /// A periodic bout's oscillators: phase k w tau and gain 1, or the modulated phase and gain.
  struct Osc {
    bool mod;
    double w, tau;
    D2 ph, m;
    Osc(const Bout& b, double t) : mod(b.mod.on), w(2.0 * kPi * b.f), tau(t - b.t0) {
      ph = mod ? b.mod.phase(w, tau) : D2{w * tau, w, 0.0};
      m = mod ? b.mod.gain(tau) : D2{1.0, 0.0, 0.0};
    }
    double angle(double k) const { return mod ? k * ph.v : k * w * tau; }
    double gain() const { return m.v; }
    /// A sin(k phase + phi0) with its derivatives.
    D2 operator()(double A, double k, double phi0) const { return mod ? mul(m, sine_of_phase(A, k, ph, phi0)) : sine(A, k * w, tau, phi0); }
  };

  /// Walk and run: steps at f (vertical, forward), sway at f/2 (a stride is two steps).
  void gait(const Bout& b, double t, double* th, double* rt, Vec3& a) const {
    const D2 e = envelope(t, b.t0, b.t1, std::min(p_.fade_s, 0.5 * (b.t1 - b.t0)));
    const Osc osc(b, t);
    const double ev = osc.mod ? e.v * osc.gain() : e.v;
    double av;
    if (b.type == Activity::walk) {
      av = b.A[2] * (std::sin(osc.angle(1.0)) + 0.3 * std::sin(osc.angle(2.0) + b.ph[0]));
    } else {
      const double d = p_.run_stance, ph = osc.angle(1.0) / (2.0 * kPi), fr = ph - std::floor(ph);
      const double h = fr < d ? std::pow(std::sin(kPi * fr / d), 2) : 0.0;
      av = b.A[2] * (h - 0.5 * d);
    }
    if (p_.foot && b.stance > 0.0) {  // still in the stance, one swing per stride
      const D2 stride{0.5 * osc.ph.v, 0.5 * osc.ph.d, 0.5 * osc.ph.dd};
      a = ev * foot_swing_acc(b.A[0], b.A[2], b.stance, stride.v);
      add(th, rt, 4, mul(e, mul(osc.m, foot_swing(b.A[4], b.stance, stride))));
    } else {
      a = ev * Vec3(b.A[0] * std::sin(osc.angle(1.0) + b.ph[1]), b.A[1] * std::sin(osc.angle(0.5) + b.ph[2]), av);
      if (p_.foot) {
        add(th, rt, 4, mul(e, osc(b.A[4], 0.5, b.ph[4])));
      } else {
        add(th, rt, 3, mul(e, osc(b.A[3], 0.5, b.ph[3])));
        add(th, rt, 4, mul(e, osc(b.A[4], 1.0, b.ph[4])));
        add(th, rt, 5, mul(e, osc(b.A[5], 0.5, b.ph[5])));
      }
    }
    if (b.turn != 0.0) {
      const D2 r = ramp(t, b.turn_t0, b.turn_T);
      add(th, rt, 0, D2{b.turn * r.v, b.turn * r.d, 0});
    }
  }

  void small(const Bout& b, double t, double* th, double* rt, Vec3& a) const {
    const D2 e = envelope(t, b.t0, b.t1, std::min(p_.fade_s, 0.5 * (b.t1 - b.t0)));
    const Osc osc(b, t);
    const double s = (osc.mod ? e.v * osc.gain() : e.v) * b.A[0] * std::sin(osc.angle(1.0) + b.ph[0]);
    a = Vec3(s * std::cos(b.dir), s * std::sin(b.dir), 0.0);
    add(th, rt, 3, mul(e, osc(b.A[3], 1.0, b.ph[1])));
    add(th, rt, 4, mul(e, osc(b.A[4], 1.0, b.ph[2])));
  }

  void posture(const Bout& b, double t, double* th, double* rt, Vec3& a, MotionSample& o) const {
    const double Tm = b.T_move, t_up = b.t0 + Tm + b.T_hold;
    // Posture ramps: down over [t0, t0 + Tm], back up over [t_up, t1].
    const D2 dn = ramp(t, b.t0, Tm), up = ramp(t, t_up, Tm);
    const D2 lvl{dn.v - up.v, dn.d - up.d, dn.dd - up.dd};
    add(th, rt, 1, D2{b.A[1] * lvl.v, b.A[1] * lvl.d, 0});
    add(th, rt, 2, D2{b.A[3] * lvl.v, b.A[3] * lvl.d, 0});
    if (b.A[0] != 0.0) {  // the forward lean and back, inside each move
      const D2 l1 = t < b.t0 + Tm ? bump(t, b.t0, Tm) : D2{}, l2 = t > t_up ? bump(t, t_up, Tm) : D2{};
      add(th, rt, 1, D2{b.A[0] * (l1.v + l2.v), b.A[0] * (l1.d + l2.d), 0});
    }
    a = Vec3(0, 0, b.A[2] * lvl.dd);
    const bool holding = t >= b.t0 + Tm && t <= t_up;
    o.active = holding ? 0 : o.active;
    if (holding) o.activity = Activity::rest;
  }

  void jump(const Bout& b, double t, double* th, double* rt, Vec3& a) const {
    double az = 0.0;
    for (const auto& j : b.jumps) {
      const double x = t - j.t0;
      if (x < 0 || x > j.Tp + j.tf + j.Tl) continue;
      if (x < j.Tp)
        az = (2.0 * j.v0 / j.Tp) * std::pow(std::sin(kPi * x / j.Tp), 2);
      else if (x < j.Tp + j.tf)
        az = -g_;
      else
        az = (2.0 * j.v0 / j.Tl) * std::pow(std::sin(kPi * (x - j.Tp - j.tf) / j.Tl), 2);
      const double T = j.Tp + j.tf + j.Tl, s = std::sin(kPi * x / T);
      add(th, rt, 4, D2{b.A[4] * s * s, b.A[4] * 2.0 * s * std::cos(kPi * x / T) * kPi / T, 0});
    }
    a = Vec3(0, 0, az);
  }

  DailyParams p_;
  double g_;
  double heading_ = 0;
  Quat q_mount_ = Quat::Identity();
  std::vector<Bout> bouts_;
};

}  // namespace

std::shared_ptr<Motion> make_daily_activity(const Params& P, const Seeds& s) { return std::make_shared<DailyActivity>(P, s); }

}  // namespace imubench::synth
