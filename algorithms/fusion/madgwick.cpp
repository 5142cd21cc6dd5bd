#include "algorithms/fusion/madgwick.hpp"

#include <cmath>

namespace imubench {

namespace {
const Quat kZ90(std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5));

// One filter step in precision T; q in the native frame, a/m raw (normalised here).
template <class T>
void madgwick_step(T q[4], T gx, T gy, T gz, T ax, T ay, T az, const T* m, T beta, T b_scale, T dt) {
  const T half = T(0.5), two = T(2);
  T q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  T d0 = half * (-q1 * gx - q2 * gy - q3 * gz);
  T d1 = half * (q0 * gx + q2 * gz - q3 * gy);
  T d2 = half * (q0 * gy - q1 * gz + q3 * gx);
  T d3 = half * (q0 * gz + q1 * gy - q2 * gx);
  const T an2 = ax * ax + ay * ay + az * az;
  if (an2 > T(0)) {
    // Reciprocal square roots times components (as the C code; a third of the divisions).
    const T ra = T(1) / std::sqrt(an2);
    ax *= ra, ay *= ra, az *= ra;
    // Accelerometer residual f_g = R(q)ᵀe_z − â and its Jacobian rows (spec §3.6).
    const T fg0 = two * (q1 * q3 - q0 * q2) - ax;
    const T fg1 = two * (q0 * q1 + q2 * q3) - ay;
    const T fg2 = two * (half - q1 * q1 - q2 * q2) - az;
    T s0 = -two * q2 * fg0 + two * q1 * fg1;
    T s1 = two * q3 * fg0 + two * q0 * fg1 - T(4) * q1 * fg2;
    T s2 = -two * q0 * fg0 + two * q3 * fg1 - T(4) * q2 * fg2;
    T s3 = two * q1 * fg0 + two * q2 * fg1;
    T mn2 = T(0);
    if (m != nullptr) mn2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
    if (mn2 > T(0)) {
      const T rm = T(1) / std::sqrt(mn2);
      const T mx = m[0] * rm, my = m[1] * rm, mz = m[2] * rm;
      // h = R(q) m̂, b = [√(h_x² + h_y²), 0, h_z] (times b_scale: 0.5 reproduces the C code).
      const T hx = two * (mx * (half - q2 * q2 - q3 * q3) + my * (q1 * q2 - q0 * q3) + mz * (q1 * q3 + q0 * q2));
      const T hy = two * (mx * (q1 * q2 + q0 * q3) + my * (half - q1 * q1 - q3 * q3) + mz * (q2 * q3 - q0 * q1));
      const T hz = two * (mx * (q1 * q3 - q0 * q2) + my * (q2 * q3 + q0 * q1) + mz * (half - q1 * q1 - q2 * q2));
      const T bx = b_scale * std::sqrt(hx * hx + hy * hy), bz = b_scale * hz;
      const T fb0 = two * bx * (half - q2 * q2 - q3 * q3) + two * bz * (q1 * q3 - q0 * q2) - mx;
      const T fb1 = two * bx * (q1 * q2 - q0 * q3) + two * bz * (q0 * q1 + q2 * q3) - my;
      const T fb2 = two * bx * (q0 * q2 + q1 * q3) + two * bz * (half - q1 * q1 - q2 * q2) - mz;
      s0 += -two * bz * q2 * fb0 + (-two * bx * q3 + two * bz * q1) * fb1 + two * bx * q2 * fb2;
      s1 += two * bz * q3 * fb0 + (two * bx * q2 + two * bz * q0) * fb1 + (two * bx * q3 - T(4) * bz * q1) * fb2;
      s2 += (-T(4) * bx * q2 - two * bz * q0) * fb0 + (two * bx * q1 + two * bz * q3) * fb1 +
            (two * bx * q0 - T(4) * bz * q2) * fb2;
      s3 += (-T(4) * bx * q3 + two * bz * q1) * fb0 + (-two * bx * q0 + two * bz * q2) * fb1 + two * bx * q1 * fb2;
    }
    const T sn2 = s0 * s0 + s1 * s1 + s2 * s2 + s3 * s3;
    if (sn2 > T(0)) {
      const T rs = T(1) / std::sqrt(sn2);
      s0 *= rs, s1 *= rs, s2 *= rs, s3 *= rs;
      d0 -= beta * s0, d1 -= beta * s1, d2 -= beta * s2, d3 -= beta * s3;
    }
  }
  q0 += d0 * dt, q1 += d1 * dt, q2 += d2 * dt, q3 += d3 * dt;
  const T rq = T(1) / std::sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  q[0] = q0 * rq, q[1] = q1 * rq, q[2] = q2 * rq, q[3] = q3 * rq;
}

// The double-precision step, the same equations arranged for a short dependency chain (the filter is
// latency-bound: each sample's q feeds the next): the gyro part of q + q̇ dt and the accelerometer /
// field normalisations are off the chain, shared products q_i q_j and rotation entries are formed
// once, sums are split into independent halves, β dt / |∇| is one division, and the mode is a
// template argument (Marg: m non-null with |m| > 0, chosen once per call). Numbers agree with the
// generic template to round-off (tests/fusion/test_speed_paths.cpp); float32 keeps the C code's order.
template <bool Marg>
void madgwick_step_d(double q[4], double gx, double gy, double gz, double ax, double ay, double az, const double* m,
                     double beta, double b_scale, double dt) {
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  const double hdt = 0.5 * dt;
  double n0 = q0 + hdt * (-q1 * gx - q2 * gy - q3 * gz);
  double n1 = q1 + hdt * (q0 * gx + q2 * gz - q3 * gy);
  double n2 = q2 + hdt * (q0 * gy - q1 * gz + q3 * gx);
  double n3 = q3 + hdt * (q0 * gz + q1 * gy - q2 * gx);
  const double an2 = ax * ax + ay * ay + az * az;
  if (an2 > 0.0) {
    const double ra = 1.0 / std::sqrt(an2);
    ax *= ra, ay *= ra, az *= ra;
    const double p01 = q0 * q1, p02 = q0 * q2, p03 = q0 * q3, p11 = q1 * q1, p12 = q1 * q2, p13 = q1 * q3,
                 p22 = q2 * q2, p23 = q2 * q3, p33 = q3 * q3;
    // Half the rotation entries: R(q) = 2 c.
    const double c20 = p13 - p02, c21 = p01 + p23, c22 = 0.5 - (p11 + p22);
    const double fg0 = 2.0 * c20 - ax, fg1 = 2.0 * c21 - ay, fg2 = 2.0 * c22 - az;
    const double t0 = 2.0 * q0, t1 = 2.0 * q1, t2 = 2.0 * q2, t3 = 2.0 * q3;
    double s0 = t1 * fg1 - t2 * fg0;
    double s1 = (t3 * fg0 + t0 * fg1) - 2.0 * t1 * fg2;
    double s2 = (t3 * fg1 - t0 * fg0) - 2.0 * t2 * fg2;
    double s3 = t1 * fg0 + t2 * fg1;
    if constexpr (Marg) {
      const double rm = 1.0 / std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      const double mx = m[0] * rm, my = m[1] * rm, mz = m[2] * rm;
      const double c00 = 0.5 - (p22 + p33), c01 = p12 - p03, c02 = p13 + p02;
      const double c10 = p12 + p03, c11 = 0.5 - (p11 + p33), c12 = p23 - p01;
      const double hx = mx * c00 + (my * c01 + mz * c02);  // h / 2 = R(q) m̂ / 2
      const double hy = mx * c10 + (my * c11 + mz * c12);
      const double hz = mx * c20 + (my * c21 + mz * c22);
      const double X = 4.0 * b_scale * std::sqrt(hx * hx + hy * hy);  // 2 b_x
      const double Z = 4.0 * b_scale * hz;                            // 2 b_z
      const double fb0 = X * c00 + (Z * c20 - mx);
      const double fb1 = X * c01 + (Z * c21 - my);
      const double fb2 = X * c02 + (Z * c22 - mz);
      s0 += (Z * q1 - X * q3) * fb1 + (X * q2 * fb2 - Z * q2 * fb0);
      s1 += (Z * q3 * fb0 + (X * q2 + Z * q0) * fb1) + (X * q3 - 2.0 * Z * q1) * fb2;
      s2 += ((-2.0 * X * q2 - Z * q0) * fb0 + (X * q1 + Z * q3) * fb1) + (X * q0 - 2.0 * Z * q2) * fb2;
      s3 += ((-2.0 * X * q3 + Z * q1) * fb0 + (Z * q2 - X * q0) * fb1) + X * q1 * fb2;
    }
    const double sn2 = (s0 * s0 + s1 * s1) + (s2 * s2 + s3 * s3);
    if (sn2 > 0.0) {
      const double c = beta * dt / std::sqrt(sn2);
      n0 -= c * s0, n1 -= c * s1, n2 -= c * s2, n3 -= c * s3;
    }
  }
  const double rq = 1.0 / std::sqrt((n0 * n0 + n1 * n1) + (n2 * n2 + n3 * n3));
  q[0] = n0 * rq, q[1] = n1 * rq, q[2] = n2 * rq, q[3] = n3 * rq;
}
}  // namespace

Quat nwu_to_enu(const Quat& q) { return kZ90 * q; }
Quat enu_to_nwu(const Quat& q) { return kZ90.conjugate() * q; }

const ParamTable<Madgwick::Params>& Madgwick::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_3D_COMMON_FIELDS(Params),
      real<Params>("beta", &Params::beta, 0.0, 100.0, "rad/s", "gradient step beta; default 0.1"),
      choice<Params>("mag_ref", &Params::mag_ref, {"correct", "xio2011"},
                     "correct (default) or xio2011: the C code's half-size field reference (BROAD regression)"),
      choice<Params>("precision", &Params::precision, {"double", "float32"}, "arithmetic precision")};
  return t;
}

Madgwick::Madgwick(const Params& p)
    : Filter3D(p), p_(p), b_scale_(p.mag_ref == "xio2011" ? 0.5 : 1.0), f32_(p.precision == "float32") {}

void NativeAttitude::set(const Quat& q_enu) {
  const Quat q = enu_to_nwu(q_enu);
  d[0] = q.w(), d[1] = q.x(), d[2] = q.y(), d[3] = q.z();
  for (int i = 0; i < 4; ++i) f[i] = static_cast<float>(d[i]);
}

void NativeAttitude::reset(const Quat* initial_enu) {
  started = initial_enu != nullptr;
  if (started) {
    set(initial_enu->normalized());
  } else {
    d[0] = 1, d[1] = d[2] = d[3] = 0;
    f[0] = 1, f[1] = f[2] = f[3] = 0;
  }
}

void NativeAttitude::start(const Vec3& a, const Vec3* m) {
  if (started) return;
  set(quat_from_acc_mag(a, m));
  started = true;
}

Quat NativeAttitude::enu(bool f32) const {
  return nwu_to_enu(f32 ? Quat(f[0], f[1], f[2], f[3]) : Quat(d[0], d[1], d[2], d[3]));
}

void Madgwick::reset(double /*fs_hz*/, const Quat* initial) { st_.reset(initial); }

void Madgwick::update(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  st_.start(a, m);
  if (f32_) {
    float mf[3];
    if (m) mf[0] = static_cast<float>(m->x()), mf[1] = static_cast<float>(m->y()), mf[2] = static_cast<float>(m->z());
    madgwick_step<float>(st_.f, float(g.x()), float(g.y()), float(g.z()), float(a.x()), float(a.y()), float(a.z()),
                         m ? mf : nullptr, float(p_.beta), float(b_scale_), float(dt));
  } else {
    if (m != nullptr && m->squaredNorm() > 0.0) {
      const double md[3] = {m->x(), m->y(), m->z()};
      madgwick_step_d<true>(st_.d, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), md, p_.beta, b_scale_, dt);
    } else {
      madgwick_step_d<false>(st_.d, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), nullptr, p_.beta, b_scale_, dt);
    }
  }
}

Quat Madgwick::q_eb() const { return st_.enu(f32_); }

Eigen::Vector4d Madgwick::gradient(const Eigen::Vector4d& q, const Vec3& a, const Vec3* m, double b_scale) {
  // The same expressions as madgwick_step, unnormalised (the step only uses the direction).
  const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  const Vec3 an = a.normalized();
  const double fg0 = 2 * (q1 * q3 - q0 * q2) - an.x(), fg1 = 2 * (q0 * q1 + q2 * q3) - an.y(),
               fg2 = 2 * (0.5 - q1 * q1 - q2 * q2) - an.z();
  Eigen::Vector4d s(-2 * q2 * fg0 + 2 * q1 * fg1, 2 * q3 * fg0 + 2 * q0 * fg1 - 4 * q1 * fg2,
                    -2 * q0 * fg0 + 2 * q3 * fg1 - 4 * q2 * fg2, 2 * q1 * fg0 + 2 * q2 * fg1);
  if (m != nullptr) {
    const Vec3 mn = m->normalized();
    const double mx = mn.x(), my = mn.y(), mz = mn.z();
    const double hx = 2 * (mx * (0.5 - q2 * q2 - q3 * q3) + my * (q1 * q2 - q0 * q3) + mz * (q1 * q3 + q0 * q2));
    const double hy = 2 * (mx * (q1 * q2 + q0 * q3) + my * (0.5 - q1 * q1 - q3 * q3) + mz * (q2 * q3 - q0 * q1));
    const double hz = 2 * (mx * (q1 * q3 - q0 * q2) + my * (q2 * q3 + q0 * q1) + mz * (0.5 - q1 * q1 - q2 * q2));
    const double bx = b_scale * std::sqrt(hx * hx + hy * hy), bz = b_scale * hz;
    const double fb0 = 2 * bx * (0.5 - q2 * q2 - q3 * q3) + 2 * bz * (q1 * q3 - q0 * q2) - mx;
    const double fb1 = 2 * bx * (q1 * q2 - q0 * q3) + 2 * bz * (q0 * q1 + q2 * q3) - my;
    const double fb2 = 2 * bx * (q0 * q2 + q1 * q3) + 2 * bz * (0.5 - q1 * q1 - q2 * q2) - mz;
    s[0] += -2 * bz * q2 * fb0 + (-2 * bx * q3 + 2 * bz * q1) * fb1 + 2 * bx * q2 * fb2;
    s[1] += 2 * bz * q3 * fb0 + (2 * bx * q2 + 2 * bz * q0) * fb1 + (2 * bx * q3 - 4 * bz * q1) * fb2;
    s[2] += (-4 * bx * q2 - 2 * bz * q0) * fb0 + (2 * bx * q1 + 2 * bz * q3) * fb1 + (2 * bx * q0 - 4 * bz * q2) * fb2;
    s[3] += (-4 * bx * q3 + 2 * bz * q1) * fb0 + (-2 * bx * q0 + 2 * bz * q2) * fb1 + 2 * bx * q1 * fb2;
  }
  return s;
}

}  // namespace imubench
