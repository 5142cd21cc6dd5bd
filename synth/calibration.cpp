// Calibration sessions (docs/synth.md#calibration-sessions): six-position (+ Ferraris turns),
// random static poses, the sphere sweep and gyroscope rotations, as a list of pieces: holds,
// quintic slerps and turns q = q_start ⊗ exp(½ angle s(τ) axis_b), whose rate angle·ṡ·axis_b is
// exact, so ∫ω along the axis equals the commanded angle. RECONSTRUCTION (our design; poses follow
// imucal's order).
#include <algorithm>
#include <cstdio>

#include "synth/motion.hpp"

namespace imubench::synth {

namespace {

Quat axis_angle(const Vec3& axis, double angle) {
  const double h = 0.5 * angle;
  const Vec3 v = std::sin(h) * axis;
  return Quat(std::cos(h), v.x(), v.y(), v.z());
}

struct Piece {
  double t0, t1;
  Quat q0;
  Vec3 axis = Vec3::UnitZ();
  double angle = 0.0;
  int label = -1;  ///< index into labels_
  bool moving = false;
};

class Session final : public Motion {
 public:
  Session(const Params& P, const Seeds& seeds) : c_(P.calib), m_e_(P.earth.m_e()) {
    SeqRng script(seeds.script), place(seeds.placement);
    const std::string& sc = P.scenario;
    if (sc == "calib_sphere") {
      sphere_ = true;
      alpha_ = 2.0 * kPi * script.uniform();
      t_move0_ = c_.lead_rest_s;
      natural_duration = c_.lead_rest_s + c_.sphere_duration_s + 2.0;
      segments.push_back({0.0, t_move0_, Activity::rest});
      segments.push_back({t_move0_, t_move0_ + c_.sphere_duration_s, Activity::rotate});
      segments.push_back({t_move0_ + c_.sphere_duration_s, natural_duration, Activity::rest});
      return;
    }
    const double heading = 2.0 * kPi * script.uniform();
    const Quat qh = axis_angle(Vec3::UnitZ(), heading);
    auto placed = [&](const Quat& q) {
      const Vec3 ax = random_unit(place);
      return (q * axis_angle(ax, std::fabs(c_.placement_sd * place.normal()))).normalized();
    };
    // Six-position poses: axis up / axis down (imucal / Ferraris order).
    const Quat six[6] = {qh * axis_angle(Vec3::UnitY(), -kPi / 2), qh * axis_angle(Vec3::UnitY(), kPi / 2),
                         qh * axis_angle(Vec3::UnitX(), kPi / 2),  qh * axis_angle(Vec3::UnitX(), -kPi / 2),
                         qh,                                       qh * axis_angle(Vec3::UnitX(), kPi)};
    const char* six_names[6] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
    if (sc == "calib_six_position") {
      Quat q = placed(six[0]);
      hold(q, c_.lead_rest_s, -1);
      for (int i = 0; i < 6; ++i) {
        const Quat qi = i == 0 ? q : placed(six[i]);
        if (i > 0) move_to(q, qi);
        q = qi;
        hold(q, draw(script, c_.hold_s), label(six_names[i]), true);
      }
      if (c_.ferraris_rotations) {
        const int up[3] = {0, 2, 4};
        const char* rot[3] = {"x_rot", "y_rot", "z_rot"};
        for (int a = 0; a < 3; ++a) {
          const Quat qa = placed(six[up[a]]);
          move_to(q, qa);
          q = qa;
          hold(q, 2.0, -1);
          turn(q, Vec3::Unit(a), 2.0 * kPi, draw(script, c_.ferraris_rate), label(rot[a]));
          hold(q, 2.0, -1);
        }
      }
    } else if (sc == "calib_random_static") {
      std::vector<Quat> qs;
      for (long i = 0; i < c_.n_poses; ++i) {
        if (c_.gravity_uniform) {
          // Gravity direction uniform on the sphere (the body "up" vector), heading random.
          const Vec3 up_b = random_unit(script);
          const Quat tilt = Quat::FromTwoVectors(up_b, Vec3::UnitZ());
          qs.push_back((axis_angle(Vec3::UnitZ(), 2.0 * kPi * script.uniform()) * tilt).normalized());
        } else {
          qs.push_back(random_rotation(script));
        }
      }
      Quat q = placed(qs[0]);
      hold(q, c_.lead_rest_s, -1);
      for (long i = 0; i < c_.n_poses; ++i) {
        if (i > 0) {
          // Through an intermediate attitude so every body axis is rotated about (gyro stage).
          const Quat mid = (q * axis_angle(random_unit(script), kPi / 2)).normalized();
          move_to(q, mid);
          const Quat qi = placed(qs[std::size_t(i)]);
          move_to(mid, qi);
          q = qi;
        }
        hold(q, draw(script, c_.hold_s), label(pose_name(i)), true);
      }
    } else {
      gyro_rotations(script, six);
    }
    natural_duration = t_ + 1.0;
    hold(pieces_.back().q0 * axis_angle(pieces_.back().axis, pieces_.back().angle), 1.0, -1);
  }

  /// calib_gyro_rotations: the known-angle turns about each axis, tilts and yaws, as c_.mode asks.
  void gyro_rotations(SeqRng& script, const Quat six[6]) {
    const bool all = c_.mode == "all";
    Quat q = six[4];
    if (c_.rest_pose && c_.lead_rest_s > 0.0)
      hold(q, c_.lead_rest_s, label("pose_rest"), true);
    else
      hold(q, c_.lead_rest_s, -1);
    int n_turn = 0, n_pose = 0;
    auto h = [&](const Quat& qq) { hold(qq, draw(script, c_.hold_s), label(pose_name(n_pose++)), true); };
    if (all || c_.mode == "known_angle") {
      const int up[3] = {0, 2, 4};
      for (int a = 0; a < 3; ++a) {
        const Quat qa = six[up[a]];
        move_to(q, qa);
        q = qa;
        h(q);
        for (long k = 0; k < c_.n_turns; ++k) {
          const double ang = (k % 2 == 0 ? 1.0 : -1.0) * c_.turn_deg * kDegToRad;
          q = turn(q, Vec3::Unit(a), ang, draw(script, c_.turn_rate), label(turn_name(n_turn++)));
          h(q);
        }
      }
    }
    if (all || c_.mode == "tilt") {
      h(q);
      for (long k = 1; k < c_.n_poses; ++k) {
        const double az = 2.0 * kPi * script.uniform();
        const Vec3 axis_e(std::cos(az), std::sin(az), 0.0);
        const Vec3 axis_b = q.conjugate() * axis_e;
        // One draw per statement: a call's arguments are evaluated in an unspecified order (GCC right
        // to left, Clang left to right); this is GCC's, in which the committed sessions were drawn.
        const double rate = draw(script, c_.turn_rate);
        const double size = draw(script, c_.tilt);
        const double angle = script.uniform() < 0.5 ? -size : size;
        q = turn(q, axis_b, angle, rate, label(turn_name(n_turn++)));
        h(q);
      }
    }
    if (all || c_.mode == "yaw") {
      if (c_.mode == "yaw") {
        const Quat tilted = random_rotation(script);
        move_to(q, tilted);
        q = tilted;
      }
      h(q);
      for (long k = 1; k < c_.n_poses; ++k) {
        const Vec3 axis_b = q.conjugate() * Vec3::UnitZ();
        const double rate = draw(script, c_.turn_rate);  // the order of the tilts' draws
        const double size = draw(script, c_.yaw);
        const double angle = script.uniform() < 0.5 ? -size : size;
        q = turn(q, axis_b, angle, rate, label(turn_name(n_turn++)));
        h(q);
      }
    }
  }

  void eval(double t, MotionSample& o) const override {
    o.label = nullptr;
    if (sphere_) return sphere(t, o);
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t, [](double x, const Piece& p) { return x < p.t0; });
    const Piece& p = it == pieces_.begin() ? pieces_.front() : *(it - 1);
    o.a_e.setZero();
    if (p.moving) {
      const D2 s = ramp(t, p.t0, p.t1 - p.t0);
      o.q = p.q0 * axis_angle(p.axis, p.angle * s.v);
      o.w = p.angle * s.d * p.axis;
      o.active = (t > p.t0 && t < p.t1) ? 1 : 0;
    } else {
      o.q = p.q0;
      o.w.setZero();
      o.active = 0;
    }
    o.intensity = o.active;
    o.activity = p.label >= 0 && labels_[std::size_t(p.label)].rfind("pose", 0) != 0 && p.moving ? Activity::turn
                 : o.active                                                                     ? Activity::rotate
                                                                                                : Activity::pose;
    if (p.label >= 0) o.label = labels_[std::size_t(p.label)].c_str();
  }

 private:
  static std::string pose_name(long i) {
    char b[32];
    std::snprintf(b, sizeof b, "pose_%02ld", i);
    return b;
  }
  static std::string turn_name(long i) {
    char b[32];
    std::snprintf(b, sizeof b, "turn_%02ld", i);
    return b;
  }
  int label(const std::string& s) {
    labels_.push_back(s);
    return int(labels_.size() - 1);
  }
  void hold(const Quat& q, double T, int lbl, bool is_pose = false) {
    pieces_.push_back(Piece{t_, t_ + T, q, Vec3::UnitZ(), 0.0, lbl, false});
    if (is_pose) poses.push_back(TimedPose{t_, t_ + T, q, labels_[std::size_t(lbl)]});
    segments.push_back({t_, t_ + T, Activity::pose});
    t_ += T;
  }
  /// Quintic slerp along the shorter way; duration max(min, 1.875·angle/rate).
  void move_to(const Quat& a, const Quat& b) {
    Quat d = a.conjugate() * b;
    if (d.w() < 0) d.coeffs() *= -1.0;
    const double vn = d.vec().norm();
    const double ang = 2.0 * std::atan2(vn, d.w());
    const Vec3 axis = vn > 0 ? Vec3(d.vec() / vn) : Vec3::UnitZ();
    const double T = std::max(c_.transition_min_s, 1.875 * ang / c_.transition_rate);
    pieces_.push_back(Piece{t_, t_ + T, a, axis, ang, -1, true});
    segments.push_back({t_, t_ + T, Activity::rotate});
    t_ += T;
  }
  Quat turn(const Quat& a, const Vec3& axis_b, double angle, double peak_rate, int lbl) {
    const double T = 1.875 * std::fabs(angle) / peak_rate;
    pieces_.push_back(Piece{t_, t_ + T, a, axis_b.normalized(), angle, lbl, true});
    turns.push_back(TimedTurn{t_, t_ + T, axis_b.normalized(), angle, labels_[std::size_t(lbl)]});
    segments.push_back({t_, t_ + T, Activity::turn});
    t_ += T;
    return (a * axis_angle(axis_b.normalized(), angle)).normalized();
  }

  /// C^2 time warp p: 0 -> 1 with quintic speed ramps; returns p and dp/dt.
  std::pair<double, double> warp(double t) const {
    const double D = c_.sphere_duration_s, r = std::min(c_.ramp_s, 0.5 * D), V = 1.0 / (D - r);
    const double x = t - t_move0_;
    auto S1 = [](double u) { return u * u * u * u * (2.5 - 3.0 * u + u * u); };  // ∫ quintic
    if (x <= 0) return {0.0, 0.0};
    if (x >= D) return {1.0, 0.0};
    if (x < r) return {V * r * S1(x / r), V * quintic(x / r).v};
    if (x > D - r) return {1.0 - V * r * S1((D - x) / r), V * quintic((D - x) / r).v};
    return {V * r * 0.5 + V * (x - r), V};
  }
  void sphere(double t, MotionSample& o) const {
    const auto [p, pd] = warp(t);
    const Vec3 axes[3] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitZ()};
    const double th[3] = {alpha_, kPi * c_.n_sweeps * p, 2.0 * kPi * c_.sphere_turns * p};
    const double rt[3] = {0.0, kPi * c_.n_sweeps * pd, 2.0 * kPi * c_.sphere_turns * pd};
    compose(Quat::Identity(), axes, th, rt, 3, o.q, o.w);
    o.a_e.setZero();
    o.active = pd > 0.0 ? 1 : 0;
    o.intensity = o.active;
    o.activity = o.active ? Activity::rotate : Activity::rest;
  }

  CalibParams c_;
  Vec3 m_e_;
  std::vector<Piece> pieces_;
  std::vector<std::string> labels_;
  double t_ = 0.0;
  bool sphere_ = false;
  double alpha_ = 0.0, t_move0_ = 0.0;
};

}  // namespace

std::shared_ptr<Motion> make_calibration(const Params& P, const Seeds& s) { return std::make_shared<Session>(P, s); }

}  // namespace imubench::synth
