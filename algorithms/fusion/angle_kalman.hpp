// The two-state angle/bias Kalman filter shared by kf, kf_dynamic, kf_quest and kf_quest_dynamic
// (spec-orientation §3.3): x = [θ, b] (deg, deg/s), x_k = Φ x_{k−1} + B ω_k with Φ = [[1, −dt], [0, 1]],
// B = [dt, 0]ᵀ, z = measured angle, H = [1, 0]. Not an algorithm itself (no registry line).
#pragma once

namespace imubench {

struct AngleKalman {
  double th = 0.0, b = 0.0;                 ///< angle (deg), gyro bias (deg/s)
  double p00 = 1.0, p01 = 0.0, p11 = 1.0;   ///< covariance (symmetric)
  double k0 = 0.0, k1 = 0.0;                ///< last gain (diagnostics)

  void init(double th0) { th = th0, b = 0.0, p00 = 1.0, p01 = 0.0, p11 = 1.0; }

  /// One predict + update. q_th, q_b: process noise (deg², (deg/s)²); r: measurement noise (deg²).
  void step(double w, double z, double dt, double q_th, double q_b, double r, bool joseph) {
    th += dt * (w - b);
    const double a00 = p00 - dt * (2.0 * p01 - dt * p11) + q_th;
    const double a01 = p01 - dt * p11;
    const double a11 = p11 + q_b;
    const double s = a00 + r;
    k0 = a00 / s;
    k1 = a01 / s;
    const double y = z - th;
    th += k0 * y;
    b += k1 * y;
    if (!joseph) {
      p00 = a00 - k0 * k0 * s;
      p01 = a01 - k0 * k1 * s;
      p11 = a11 - k1 * k1 * s;
    } else {
      // (I − KH) P⁻ (I − KH)ᵀ + K r Kᵀ: stays positive semi-definite under round-off.
      const double m = 1.0 - k0;
      p00 = m * m * a00 + k0 * k0 * r;
      p01 = m * (a01 - k1 * a00) + k0 * k1 * r;
      p11 = a11 - 2.0 * k1 * a01 + k1 * k1 * a00 + k1 * k1 * r;
    }
  }
};

}  // namespace imubench
