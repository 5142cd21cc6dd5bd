// The two-state angle/bias Kalman filter shared by kf, kf_dynamic, kf_quest and kf_quest_dynamic
// (docs/studies/orientation.md#kalman-filter): x = [θ, b] (deg, deg/s), x_k = Φ x_{k−1} + B ω_k
// with Φ = [[1, −dt], [0, 1]], B = [dt, 0]ᵀ, z = measured angle, H = [1, 0]. Not an algorithm
// itself (no registry line).
//
// Steady state: P and the gains do not depend on the data, and with constant (dt, Q, R) the Riccati
// recursion converges. Once a step changes every entry of P by at most kFreezeTol relative, P and
// the gains are frozen while (dt, Q, R) stay the same, and a step is the state update alone (no
// division, no covariance chain: the kf's batch cost halves; written as a linear map, see steady()). Without freezing, P would not settle
// anyway: the P⁻ − K S Kᵀ form random-walks in its last bits (≈ 1e-14 relative per step, measured)
// and follows the last-bit jitter of dt (≈ 1e-12 relative at t ≈ 1000 s, hence the tolerance). dt may differ from the frozen step's by
// kDtTol relative (timestamps k/fs give differences that vary in their last bits; the state update always uses the sample's own dt); a
// larger change of dt or any change of the noise terms (kf_dynamic's switch) unfreezes.
// tests/fusion/test_speed_paths.cpp bounds the angle difference to a never-frozen recursion.
#pragma once

#include <cmath>
#include <cstddef>

namespace imubench {

/// The covariance arithmetic of AngleKalman::full_step, for one filter (T = double) or a vector of
/// parameter lanes (angle_kalman_lanes.cpp), so both perform the same operations in the same order:
/// from P, dt and the noise the gain k = P⁻Hᵀ/s (s = P⁻₀₀ + r) and P in place, updated as P⁻ − K s Kᵀ
/// or, `joseph`, as (I − KH) P⁻ (I − KH)ᵀ + K r Kᵀ (positive semi-definite under round-off).
/// P⁻ = Φ P Φᵀ + Q.
template <class T>
[[gnu::always_inline]] inline void kalman_update_covariance(T& p00, T& p01, T& p11, double dt, T q_th, T q_b, T r, bool joseph, T& k0,
                                                            T& k1) {
  const T a00 = p00 - dt * (2.0 * p01 - dt * p11) + q_th;
  const T a01 = p01 - dt * p11;
  const T a11 = p11 + q_b;
  const T s = a00 + r;
  k0 = a00 / s;
  k1 = a01 / s;
  if (!joseph) {
    p00 = a00 - k0 * k0 * s;
    p01 = a01 - k0 * k1 * s;
    p11 = a11 - k1 * k1 * s;
  } else {
    const T m = 1.0 - k0;
    p00 = m * m * a00 + k0 * k0 * r;
    p01 = m * (a01 - k1 * a00) + k0 * k1 * r;
    p11 = a11 - 2.0 * k1 * a01 + k1 * k1 * a00 + k1 * k1 * r;
  }
}

struct AngleKalman {
  static constexpr double kFreezeTol = 1e-12;
  static constexpr double kDtTol = 1e-9;

  double th = 0.0, b = 0.0;                 ///< angle (deg), gyro bias (deg/s)
  double p00 = 1.0, p01 = 0.0, p11 = 1.0;   ///< covariance (symmetric)
  double k0 = 0.0, k1 = 0.0;                ///< last gain (diagnostics)
  bool frozen = false;                      ///< P and the gains frozen (see the file comment)
  bool allow_freeze = true;                 ///< test hook: false = the full recursion at every step

  /// x = [th0, 0], P = p0 I.
  void init(double th0, double p0 = 1.0) { th = th0, b = 0.0, p00 = p0, p01 = 0.0, p11 = p0, frozen = false; }

  /// One predict + update. q_th, q_b: process noise (deg², (deg/s)²); r: measurement noise (deg²).
  void step(double w, double z, double dt, double q_th, double q_b, double r, bool joseph) {
    if (frozen && same_model(dt, q_th, q_b, r, joseph)) {
      steady_step(w, z, dt);
      return;
    }
    const double o00 = p00, o01 = p01, o11 = p11;
    full_step(w, z, dt, q_th, q_b, r, joseph);
    frozen = allow_freeze && settled(o00, p00) && settled(o01, p01) && settled(o11, p11);
    if (frozen) f_dt_ = dt, f_qth_ = q_th, f_qb_ = q_b, f_r_ = r, f_joseph_ = joseph;
  }

  /// n steps with constant noise terms; th after each step to out[k]. The same numbers as n calls of
  /// step(); the frozen stretches run as a tight loop. Returns the number of frozen steps.
  std::size_t run(const double* w, const double* z, const double* dt, std::size_t n, double q_th, double q_b, double r,
                  bool joseph, double* out) {
    std::size_t fast = 0;
    for (std::size_t k = 0; k < n;) {
      if (frozen && same_model(dt[k], q_th, q_b, r, joseph)) {
        const double h = f_dt_, tol = kDtTol * f_dt_;
        const std::size_t k0_ = k;
        double t = th, c = b;  // in registers: through the members, every step would store and reload them
        for (; k < n && std::abs(dt[k] - h) <= tol; ++k) {
          steady(t, c, w[k], z[k], dt[k]);
          out[k] = t;
        }
        th = t, b = c;
        fast += k - k0_;
        continue;
      }
      step(w[k], z[k], dt[k], q_th, q_b, r, joseph);
      out[k] = th;
      ++k;
    }
    return fast;
  }

 private:
  double f_dt_ = 0.0, f_qth_ = 0.0, f_qb_ = 0.0, f_r_ = 0.0;
  bool f_joseph_ = false;

  static bool settled(double before, double after) { return std::abs(after - before) <= kFreezeTol * std::abs(after); }
  bool same_model(double dt, double q_th, double q_b, double r, bool joseph) const {
    return std::abs(dt - f_dt_) <= kDtTol * f_dt_ && q_th == f_qth_ && q_b == f_qb_ && r == f_r_ && joseph == f_joseph_;
  }

  void steady_step(double w, double z, double dt) { steady(th, b, w, z, dt); }

  // The frozen step θ += dt (w − b); y = z − θ; θ += k0 y; b += k1 y as the linear map it is, with
  // a = 1 − k0: θ' = (a θ − a dt b) + (a dt w + k0 z), b' = ((1 + k1 dt) b − k1 θ) + k1 (z − dt w).
  // Equal to round-off; each state waits for one multiplication and two additions per sample (the
  // sequential form waits for four of each), the input terms are formed beside.
  void steady(double& t, double& c, double w, double z, double dt) const {
    const double a = 1.0 - k0, ad = a * dt, e = 1.0 + k1 * dt;
    const double u0 = ad * w + k0 * z, u1 = k1 * (z - dt * w);
    const double t1 = (a * t - ad * c) + u0;
    c = (e * c - k1 * t) + u1;
    t = t1;
  }

  void full_step(double w, double z, double dt, double q_th, double q_b, double r, bool joseph) {
    th += dt * (w - b);
    kalman_update_covariance(p00, p01, p11, dt, q_th, q_b, r, joseph, k0, k1);
    const double y = z - th;
    th += k0 * y;
    b += k1 * y;
  }
};

}  // namespace imubench
