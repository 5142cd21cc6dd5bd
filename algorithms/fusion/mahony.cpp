#include "algorithms/fusion/mahony.hpp"

#include <cmath>

#include "algorithms/fusion/madgwick.hpp"

namespace imubench {

namespace {
template <class T>
void mahony_step(T q[4], T integral[3], T gx, T gy, T gz, T ax, T ay, T az, const T* m, T kp, T ki, T dt) {
  const T half = T(0.5), two = T(2);
  T q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  const T an = std::sqrt(ax * ax + ay * ay + az * az);
  if (an > T(0)) {
    ax /= an, ay /= an, az /= an;
    // v̂ = R(q)ᵀ e_z
    const T vx = two * (q1 * q3 - q0 * q2), vy = two * (q0 * q1 + q2 * q3), vz = two * (half - q1 * q1 - q2 * q2);
    T ex = ay * vz - az * vy, ey = az * vx - ax * vz, ez = ax * vy - ay * vx;
    T mn = T(0);
    if (m != nullptr) mn = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (mn > T(0)) {
      const T mx = m[0] / mn, my = m[1] / mn, mz = m[2] / mn;
      const T hx = two * (mx * (half - q2 * q2 - q3 * q3) + my * (q1 * q2 - q0 * q3) + mz * (q1 * q3 + q0 * q2));
      const T hy = two * (mx * (q1 * q2 + q0 * q3) + my * (half - q1 * q1 - q3 * q3) + mz * (q2 * q3 - q0 * q1));
      const T bx = std::sqrt(hx * hx + hy * hy);
      const T bz = two * (mx * (q1 * q3 - q0 * q2) + my * (q2 * q3 + q0 * q1) + mz * (half - q1 * q1 - q2 * q2));
      // ŵ = R(q)ᵀ b
      const T wx = two * (bx * (half - q2 * q2 - q3 * q3) + bz * (q1 * q3 - q0 * q2));
      const T wy = two * (bx * (q1 * q2 - q0 * q3) + bz * (q0 * q1 + q2 * q3));
      const T wz = two * (bx * (q0 * q2 + q1 * q3) + bz * (half - q1 * q1 - q2 * q2));
      ex += my * wz - mz * wy, ey += mz * wx - mx * wz, ez += mx * wy - my * wx;
    }
    if (ki > T(0)) {
      integral[0] += ki * ex * dt, integral[1] += ki * ey * dt, integral[2] += ki * ez * dt;
      gx += integral[0], gy += integral[1], gz += integral[2];
    } else {
      integral[0] = integral[1] = integral[2] = T(0);
    }
    gx += kp * ex, gy += kp * ey, gz += kp * ez;
  }
  const T hdt = half * dt;
  gx *= hdt, gy *= hdt, gz *= hdt;
  const T a0 = q0, a1 = q1, a2 = q2;
  q0 += -a1 * gx - a2 * gy - q3 * gz;
  q1 += a0 * gx + a2 * gz - q3 * gy;
  q2 += a0 * gy - a1 * gz + q3 * gx;
  q3 += a0 * gz + a1 * gy - a2 * gx;
  const T qn = std::sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  q[0] = q0 / qn, q[1] = q1 / qn, q[2] = q2 / qn, q[3] = q3 / qn;
}
}  // namespace

const ParamTable<Mahony::Params>& Mahony::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_3D_COMMON_FIELDS(Params),
      real<Params>("kp", &Params::kp, 0.0, 100.0, "rad/s", "proportional gain Kp; default 0.5"),
      real<Params>("ki", &Params::ki, 0.0, 100.0, "rad/s^2", "integral gain Ki; default 0 (off)"),
      choice<Params>("precision", &Params::precision, {"double", "float32"}, "arithmetic precision")};
  return t;
}

void Mahony::reset(double /*fs_hz*/, const Quat* initial) {
  started_ = initial != nullptr;
  const Quat q = initial ? enu_to_nwu(initial->normalized()) : Quat::Identity();
  q_[0] = q.w(), q_[1] = q.x(), q_[2] = q.y(), q_[3] = q.z();
  for (int i = 0; i < 4; ++i) qf_[i] = static_cast<float>(q_[i]);
  for (int i = 0; i < 3; ++i) i_[i] = 0.0, if_[i] = 0.0f;
}

void Mahony::update(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  if (!started_) {
    const Quat q = enu_to_nwu(quat_from_acc_mag(a, m));
    q_[0] = q.w(), q_[1] = q.x(), q_[2] = q.y(), q_[3] = q.z();
    for (int i = 0; i < 4; ++i) qf_[i] = static_cast<float>(q_[i]);
    started_ = true;
  }
  if (f32_) {
    float mf[3];
    if (m) mf[0] = float(m->x()), mf[1] = float(m->y()), mf[2] = float(m->z());
    mahony_step<float>(qf_, if_, float(g.x()), float(g.y()), float(g.z()), float(a.x()), float(a.y()), float(a.z()),
                       m ? mf : nullptr, float(p_.kp), float(p_.ki), float(dt));
  } else {
    double md[3];
    if (m) md[0] = m->x(), md[1] = m->y(), md[2] = m->z();
    mahony_step<double>(q_, i_, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), m ? md : nullptr, p_.kp, p_.ki, dt);
  }
}

Quat Mahony::q_eb() const {
  return nwu_to_enu(f32_ ? Quat(qf_[0], qf_[1], qf_[2], qf_[3]) : Quat(q_[0], q_[1], q_[2], q_[3]));
}

Diagnostics Mahony::diagnostics() const {
  if (f32_) return {{"bias_x", if_[0]}, {"bias_y", if_[1]}, {"bias_z", if_[2]}};
  return {{"bias_x", i_[0]}, {"bias_y", i_[1]}, {"bias_z", i_[2]}};
}

}  // namespace imubench
