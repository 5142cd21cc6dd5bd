#include "synth/motion.hpp"

#include "algorithms/core/quaternion.hpp"

namespace imubench::synth {

void compose(const Quat& q0, const Vec3* axes, const double* theta, const double* rate, int n, Quat& q, Vec3& w) {
  q = q0;
  w.setZero();
  for (int j = 0; j < n; ++j) {
    if (theta[j] == 0.0 && rate[j] == 0.0) continue;  // identity factor (most axes at rest)
    const double h = 0.5 * theta[j];
    const Quat e(std::cos(h), std::sin(h) * axes[j].x(), std::sin(h) * axes[j].y(), std::sin(h) * axes[j].z());
    q = q * e;
    // w <- R_jᵀ w + θ̇_j n_j
    w = e.conjugate() * w + rate[j] * axes[j];
  }
}

Quat random_rotation(SeqRng& r) {
  const double u1 = r.uniform(), u2 = r.uniform(), u3 = r.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double t1 = 2.0 * kPi * u2, t2 = 2.0 * kPi * u3;
  Quat q(b * std::cos(t2), a * std::sin(t1), a * std::cos(t1), b * std::sin(t2));
  return q.normalized();
}

Vec3 random_unit(SeqRng& r) {
  const double z = 2.0 * r.uniform() - 1.0, phi = 2.0 * kPi * r.uniform();
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

}  // namespace imubench::synth
