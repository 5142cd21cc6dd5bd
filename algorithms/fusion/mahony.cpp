#include "algorithms/fusion/mahony.hpp"

#include <cmath>

#include "algorithms/fusion/madgwick.hpp"

namespace imubench {

namespace {
// One step in precision T. The evaluation order is the widely copied C code's (x-io 2011: half
// vectors, reciprocal-square-root normalisation, gains doubled, a fixed sample period), because in
// float32 the published BROAD numbers depend on it at the 0.01 deg level; in double the order is
// immaterial. two_kp = 2 Kp and two_ki = 2 Ki multiply the half errors, so the law is e = 2 half_e.
template <class T>
void mahony_step(T q[4], T integral[3], T gx, T gy, T gz, T ax, T ay, T az, const T* m, T two_kp, T two_ki, T dt) {
  const T half = T(0.5), two = T(2), one = T(1);
  T q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  if (!(ax == T(0) && ay == T(0) && az == T(0))) {
    T r = one / std::sqrt(ax * ax + ay * ay + az * az);
    ax *= r, ay *= r, az *= r;
    T hex, hey, hez;
    if (m != nullptr) {
      T mx = m[0], my = m[1], mz = m[2];
      r = one / std::sqrt(mx * mx + my * my + mz * mz);
      mx *= r, my *= r, mz *= r;
      const T q0q0 = q0 * q0, q0q1 = q0 * q1, q0q2 = q0 * q2, q0q3 = q0 * q3, q1q1 = q1 * q1, q1q2 = q1 * q2,
              q1q3 = q1 * q3, q2q2 = q2 * q2, q2q3 = q2 * q3, q3q3 = q3 * q3;
      // h = R(q) m̂ and b = [√(h_x² + h_y²), 0, h_z] (full size: Mahony's code has no halving bug).
      const T hx = two * (mx * (half - q2q2 - q3q3) + my * (q1q2 - q0q3) + mz * (q1q3 + q0q2));
      const T hy = two * (mx * (q1q2 + q0q3) + my * (half - q1q1 - q3q3) + mz * (q2q3 - q0q1));
      const T bx = std::sqrt(hx * hx + hy * hy);
      const T bz = two * (mx * (q1q3 - q0q2) + my * (q2q3 + q0q1) + mz * (half - q1q1 - q2q2));
      // ½ v̂ = ½ R(q)ᵀ e_z and ½ ŵ = ½ R(q)ᵀ b.
      const T vx = q1q3 - q0q2, vy = q0q1 + q2q3, vz = q0q0 - half + q3q3;
      const T wx = bx * (half - q2q2 - q3q3) + bz * (q1q3 - q0q2);
      const T wy = bx * (q1q2 - q0q3) + bz * (q0q1 + q2q3);
      const T wz = bx * (q0q2 + q1q3) + bz * (half - q1q1 - q2q2);
      hex = (ay * vz - az * vy) + (my * wz - mz * wy);
      hey = (az * vx - ax * vz) + (mz * wx - mx * wz);
      hez = (ax * vy - ay * vx) + (mx * wy - my * wx);
    } else {
      const T vx = q1 * q3 - q0 * q2, vy = q0 * q1 + q2 * q3, vz = q0 * q0 - half + q3 * q3;
      hex = ay * vz - az * vy, hey = az * vx - ax * vz, hez = ax * vy - ay * vx;
    }
    if (two_ki > T(0)) {
      integral[0] += two_ki * hex * dt, integral[1] += two_ki * hey * dt, integral[2] += two_ki * hez * dt;
      gx += integral[0], gy += integral[1], gz += integral[2];
    } else {
      integral[0] = integral[1] = integral[2] = T(0);  // no wind-up while the integral term is off
    }
    gx += two_kp * hex, gy += two_kp * hey, gz += two_kp * hez;
  }
  const T hdt = half * dt;
  gx *= hdt, gy *= hdt, gz *= hdt;
  const T a0 = q0, a1 = q1, a2 = q2;
  q0 += -a1 * gx - a2 * gy - q3 * gz;
  q1 += a0 * gx + a2 * gz - q3 * gy;
  q2 += a0 * gy - a1 * gz + q3 * gx;
  q3 += a0 * gz + a1 * gy - a2 * gx;
  const T r = one / std::sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  q[0] = q0 * r, q[1] = q1 * r, q[2] = q2 * r, q[3] = q3 * r;
}
}  // namespace

const ParamTable<Mahony::Params>& Mahony::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_XIO_COMMON_FIELDS(Params),
      real<Params>("kp", &Params::kp, 0.0, 100.0, "rad/s", "proportional gain Kp; default 0.5"),
      real<Params>("ki", &Params::ki, 0.0, 100.0, "rad/s^2", "integral gain Ki; default 0.1 (0 = off)")};
  return t;
}

void Mahony::reset(double fs_hz, const Quat* initial) {
  st_.reset(initial);
  // The C code's fixed period 1.0f / sampleFreq (float32 mode only; double mode uses each dt).
  dt_f32_ = fs_hz > 0.0 ? 1.0f / static_cast<float>(fs_hz) : 0.0f;
  for (int i = 0; i < 3; ++i) i_[i] = 0.0, if_[i] = 0.0f;
}

void Mahony::update(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  st_.start(a, m);
  if (f32_) {
    float mf[3];
    if (m) mf[0] = float(m->x()), mf[1] = float(m->y()), mf[2] = float(m->z());
    mahony_step<float>(st_.f, if_, float(g.x()), float(g.y()), float(g.z()), float(a.x()), float(a.y()), float(a.z()),
                       m ? mf : nullptr, 2.0f * float(p_.kp), 2.0f * float(p_.ki),
                       dt_f32_ > 0.0f ? dt_f32_ : float(dt));
  } else {
    double md[3];
    if (m) md[0] = m->x(), md[1] = m->y(), md[2] = m->z();
    mahony_step<double>(st_.d, i_, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), m ? md : nullptr, 2.0 * p_.kp, 2.0 * p_.ki, dt);
  }
}

Quat Mahony::q_eb() const { return st_.enu(f32_); }

Diagnostics Mahony::diagnostics() const {
  if (f32_) return {{"bias_x", if_[0]}, {"bias_y", if_[1]}, {"bias_z", if_[2]}};
  return {{"bias_x", i_[0]}, {"bias_y", i_[1]}, {"bias_z", i_[2]}};
}

}  // namespace imubench
