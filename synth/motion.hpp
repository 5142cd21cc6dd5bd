// Analytic trajectories (docs/synth.md#motion-scenarios): q_eb(t), omega_b(t), acc_lin_e(t) and
// labels in continuous time. Attitudes are products of elementary rotations with C^2 angle
// functions, so omega_b is their exact derivative. RECONSTRUCTION (our design).
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/types.hpp"
#include "synth/params.hpp"
#include "synth/rng.hpp"
#include "synth/synth.hpp"

namespace imubench::synth {

struct MotionSample {
  Quat q = Quat::Identity();
  Vec3 w = Vec3::Zero();
  Vec3 a_e = Vec3::Zero();
  double angle = 0.0, rate = 0.0;
  std::uint8_t active = 0, intensity = 0;
  Activity activity = Activity::rest;
  const char* label = nullptr;  ///< calibration section label, or null
};

/// Value and two derivatives of a scalar function of time.
struct D2 {
  double v = 0.0, d = 0.0, dd = 0.0;
};

/// Quintic rest-to-rest ramp s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1], clamped outside.
inline D2 quintic(double tau) {
  if (tau <= 0.0) return {0.0, 0.0, 0.0};
  if (tau >= 1.0) return {1.0, 0.0, 0.0};
  const double t2 = tau * tau, t3 = t2 * tau;
  return {t3 * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - 2.0 * tau + t2), 60.0 * tau - 180.0 * t2 + 120.0 * t3};
}
/// Ramp from 0 at t0 to 1 at t0 + T, derivatives in t.
inline D2 ramp(double t, double t0, double T) {
  D2 s = quintic((t - t0) / T);
  return {s.v, s.d / T, s.dd / (T * T)};
}
/// Envelope: up over [a, a + f], 1, down over [b - f, b]; 0 outside [a, b].
inline D2 envelope(double t, double a, double b, double f) {
  if (t <= a || t >= b) return {};
  if (t < a + f) return ramp(t, a, f);
  if (t > b - f) {
    D2 r = ramp(b - t, 0.0, f);
    return {r.v, -r.d, r.dd};
  }
  return {1.0, 0.0, 0.0};
}
inline D2 mul(const D2& a, const D2& b) { return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd}; }

/// Sum of sinusoids A_i sin(2 pi f_i t + phi_i).
struct Sines {
  std::vector<double> A, f, phi;
  D2 at(double t) const {
    D2 r;
    for (std::size_t i = 0; i < A.size(); ++i) {
      const double w = 2.0 * kPiD * f[i];
      const double s = std::sin(w * t + phi[i]), c = std::cos(w * t + phi[i]);
      r.v += A[i] * s;
      r.d += A[i] * w * c;
      r.dd -= A[i] * w * w * s;
    }
    return r;
  }
  static constexpr double kPiD = 3.14159265358979323846;
};

/// q = q0 ⊗ Π_j exp(½ θ_j n_j); omega_b = Σ_j (Π_{i>j} R_iᵀ) θ̇_j n_j.
void compose(const Quat& q0, const Vec3* axes, const double* theta, const double* rate, int n, Quat& q, Vec3& w);

class Motion : public Trajectory {
 public:
  virtual void eval(double t, MotionSample& s) const = 0;
  Quat q_eb(double t) const override {
    MotionSample s;
    eval(t, s);
    return s.q;
  }
  Vec3 omega_b(double t) const override {
    MotionSample s;
    eval(t, s);
    return s.w;
  }
  Vec3 acc_lin_e(double t) const override {
    MotionSample s;
    eval(t, s);
    return s.a_e;
  }

  struct TimedPose {
    double t0, t1;
    Quat q;
    std::string label;
  };
  struct TimedTurn {
    double t0, t1;
    Vec3 axis_b;
    double angle;
    std::string label;
  };
  struct TimedSegment {
    double t0, t1;
    Activity activity;
  };
  std::vector<TimedPose> poses;
  std::vector<TimedTurn> turns;
  std::vector<TimedSegment> segments;
  double natural_duration = 0.0;  ///< calibration sessions: their own length (s)
  bool has_angle = false;
};

struct Seeds {
  std::uint64_t script, shape, placement, variation;
};

std::shared_ptr<Motion> make_limb_pitch(const Params& P, const Seeds& s);
std::shared_ptr<Motion> make_daily_activity(const Params& P, const Seeds& s);
std::shared_ptr<Motion> make_random_rotation(const Params& P, const Seeds& s);
std::shared_ptr<Motion> make_calibration(const Params& P, const Seeds& s);
std::shared_ptr<Motion> make_replay(const Params& P, const Seeds& s);

/// Helpers shared by the builders.
Quat random_rotation(SeqRng& r);  ///< uniform on SO(3) (Shoemake)
Vec3 random_unit(SeqRng& r);

}  // namespace imubench::synth
