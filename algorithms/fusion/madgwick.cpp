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

// The double-precision step: the same equations, arranged so that one sample costs few operations
// and a short dependency chain (each sample's q feeds the next). Exact arithmetic throughout (no
// approximate reciprocal square root, no float); numbers agree with the textbook step to round-off
// (tests/fusion/test_speed_paths.cpp). Three rearrangements:
//  - Homogeneous state: st.n ∝ q is never renormalised on the chain. The rotation entries are the
//    quadratic forms of n times w = 1/|n|² (a division without a square root); Madgwick's Jacobian
//    is linear in q, so it is evaluated at n (the overall |n| cancels in ∇/|∇|); the next n is
//    r (n + ½ dt n ⊗ ω) − β dt ∇/|∇| with r = 1/|n|, i.e. q + q̇ dt without the final division.
//  - The gradient in vector form. For one reference / residual pair (d, f) of the objective
//    (gravity: e_z, f_g; field: b, f_b) the paper's Jᵀf is, with q = [q0, v],
//      Jᵀf = 2 [v·(f × d);  q0 (f × d) + d (v·f) + f (v·d) − 2 (d·f) v],
//    (the gradient of dᵀR(q)f for the homogeneous rotation, minus 2 (d·f) q: the paper's diagonal
//    entries are written "½ − q_i² − q_j²"), so both pairs sum into S = Σ d·f, C = Σ f × d and
//    P = Σ d (v·f) + f (v·d), and ∇ ∝ [v·C; q0 C + P − 2 S v]: fewer multiplications than the
//    expanded rows.
//  - Off the chain: the gyro part, the accelerometer / field normalisations, and the field's
//    square root, taken of the unscaled N h so it waits for no division and expanded so that only
//    one multiply-add of ∇ waits for it (see the field pair below); 1/|∇| is formed as
//    √(|∇|²) / |∇|², square root and division side by side; w and r of the next step are formed
//    at the end of this one, with the unit output q_z(+90°) ⊗ r n (ENU).
// The mode is a template argument (Marg: m non-null with |m| > 0, chosen once per call);
// float32 keeps the C code's order (madgwick_step above). Always inlined: as a call, its dozen
// arguments and the state cross the call boundary in memory (measured 4 ns per sample slower).
template <bool Marg>
[[gnu::always_inline]] inline void madgwick_step_d(MadgwickDoubleState& st, double q_enu[4], double gx, double gy,
                                                   double gz, double ax, double ay, double az, const double* m,
                                                   double beta, double b_scale, double dt) {
  // Source order keeps few values live at a time (SSE2 has 16 registers; spills cost more than the
  // arithmetic): the gyro part, off the chain, comes last; the gravity pair joins the sums last.
  const double n0 = st.n[0], n1 = st.n[1], n2 = st.n[2], n3 = st.n[3], w = st.w;
  const double an2 = ax * ax + ay * ay + az * az;
  double k = 0.0, s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  if (an2 > 0.0) {
    const double ra = 1.0 / std::sqrt(an2);
    const double p00 = n0 * n0, p01 = n0 * n1, p02 = n0 * n2, p03 = n0 * n3, p11 = n1 * n1, p12 = n1 * n2,
                 p13 = n1 * n3, p22 = n2 * n2, p23 = n2 * n3, p33 = n3 * n3;
    // Third row of N R(q): R(q)ᵀe_z = w T.
    const double T0 = 2.0 * (p13 - p02), T1 = 2.0 * (p01 + p23), T2 = (p00 + p33) - (p11 + p22);
    const double t0 = w * T0, t1 = w * T1, t2 = w * T2;
    const double fg0 = t0 - ax * ra, fg1 = t1 - ay * ra, fg2 = t2 - az * ra;  // f_g = R(q)ᵀe_z − â
    // Gravity pair (d = e_z): d·f = f_g,z; f × d = (f_g,y, −f_g,x, 0); d (v·f) + f (v·d) = e_z (v·f_g) + n3 f_g.
    double S, C0, C1, C2, P0, P1, P2;
    if constexpr (Marg) {
      const double rm = 1.0 / std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      const double mx = m[0] * rm, my = m[1] * rm, mz = m[2] * rm;
      // First two rows of N R(q); N h = N R(q) m̂.
      const double U0 = (p00 + p11) - (p22 + p33), U1 = 2.0 * (p12 - p03), U2 = 2.0 * (p13 + p02);
      const double V0 = 2.0 * (p12 + p03), V1 = (p00 + p22) - (p11 + p33), V2 = 2.0 * (p23 - p01);
      const double Hx = U0 * mx + (U1 * my + U2 * mz);
      const double Hy = V0 * mx + (V1 * my + V2 * mz);
      const double Hz = T0 * mx + (T1 * my + T2 * mz);
      // b = [√(h_x² + h_y²), 0, h_z] (times b_scale: 0.5 reproduces the C code);
      // f_b = R(q)ᵀb − m̂ = b_x u + F with u the first row of R(q), F = b_z (third row) − m̂.
      // The field pair's S, C, P are quadratic in b_x: with b_x² = B2 known before the square root,
      // ∇ = (terms of order 0 and 2) + b_x (terms of order 1), so one multiply-add waits for it.
      const double bw = b_scale * w;
      const double bz = bw * Hz;
      const double F0 = bz * t0 - mx, F1 = bz * t1 - my, F2 = bz * t2 - mz;
      const double u0 = w * U0, u1 = w * U1, u2 = w * U2;
      const double H2 = Hx * Hx + Hy * Hy;
      const double B2 = (bw * bw) * H2;  // b_x² without the square root
      const double vu = n1 * u0 + n2 * u1 + n3 * u2, vF = n1 * F0 + n2 * F1 + n3 * F2, zn3 = bz * n3;
      // Order 1 in b_x: S = F_x + b_z u_z, C = (b_z u_y, F_z − b_z u_x, −F_y), P = b (v·u)-terms.
      const double S1 = F0 + bz * u2;
      const double D0 = bz * u1, D1 = F2 - bz * u0, D2 = -F1;
      const double Q0 = vF + (zn3 * u0 + n1 * F0), Q1 = zn3 * u1 + n1 * F1, Q2 = bz * vu + (zn3 * u2 + n1 * F2);
      const double S12 = 2.0 * S1;
      const double e0 = n1 * D0 + n2 * D1 + n3 * D2;
      const double e1 = n0 * D0 + (Q0 - S12 * n1);
      const double e2 = n0 * D1 + (Q1 - S12 * n2);
      const double e3 = n0 * D2 + (Q2 - S12 * n3);
      // Orders 0 and 2 (times B2) with the gravity pair.
      S = fg2 + (bz * F2 + B2 * u0);
      C0 = fg1 + bz * F1, C1 = (B2 * u2 - bz * F0) - fg0, C2 = -B2 * u1;
      P0 = n3 * fg0 + (zn3 * F0 + B2 * (vu + n1 * u0));
      P1 = n3 * fg1 + (zn3 * F1 + B2 * (n1 * u1));
      P2 = (n3 * fg2 + (n1 * fg0 + n2 * fg1 + n3 * fg2)) + (bz * vF + (zn3 * F2 + B2 * (n1 * u2)));
      const double bx = bw * std::sqrt(H2);
      const double S2 = 2.0 * S;
      s0 = (n1 * C0 + n2 * C1 + n3 * C2) + bx * e0;
      s1 = (n0 * C0 + (P0 - S2 * n1)) + bx * e1;
      s2 = (n0 * C1 + (P1 - S2 * n2)) + bx * e2;
      s3 = (n0 * C2 + (P2 - S2 * n3)) + bx * e3;
    } else {
      S = fg2, C0 = fg1, C1 = -fg0, C2 = 0.0;
      P0 = n3 * fg0, P1 = n3 * fg1, P2 = n3 * fg2 + (n1 * fg0 + n2 * fg1 + n3 * fg2);
      const double S2 = 2.0 * S;
      s0 = n1 * C0 + n2 * C1 + n3 * C2;
      s1 = n0 * C0 + (P0 - S2 * n1);
      s2 = n0 * C1 + (P1 - S2 * n2);
      s3 = n0 * C2 + (P2 - S2 * n3);
    }
    const double sn2 = (s0 * s0 + s1 * s1) + (s2 * s2 + s3 * s3);
    if (sn2 > 0.0) k = std::sqrt(sn2) * (beta * dt / sn2);  // β dt / |∇|
  }
  // r (n + ½ dt n ⊗ ω) − β dt ∇/|∇| = q + q̇ dt.
  const double r = st.r, hdt = 0.5 * dt;
  gx *= hdt, gy *= hdt, gz *= hdt;
  const double g0 = r * (n0 - (n1 * gx + n2 * gy + n3 * gz)) - k * s0;
  const double g1 = r * (n1 + (n0 * gx + n2 * gz - n3 * gy)) - k * s1;
  const double g2 = r * (n2 + (n0 * gy - n1 * gz + n3 * gx)) - k * s2;
  const double g3 = r * (n3 + (n0 * gz + n1 * gy - n2 * gx)) - k * s3;
  const double N = (g0 * g0 + g1 * g1) + (g2 * g2 + g3 * g3);
  st.n[0] = g0, st.n[1] = g1, st.n[2] = g2, st.n[3] = g3;
  st.w = 1.0 / N;
  st.r = std::sqrt(N) * st.w;
  // The unit output in ENU, q_z(+90°) ⊗ r n = (r/√2) [n0 − n3, n1 − n2, n2 + n1, n3 + n0], folded
  // into the scaling (q_eb() then returns it without a quaternion product).
  const double cr = kZ90.w() * st.r;
  q_enu[0] = cr * (g0 - g3), q_enu[1] = cr * (g1 - g2), q_enu[2] = cr * (g2 + g1), q_enu[3] = cr * (g3 + g0);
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

void Madgwick::reset(double /*fs_hz*/, const Quat* initial) {
  st_.reset(initial);
  start_double();
}

void Madgwick::start_double() {
  ds_ = {{st_.d[0], st_.d[1], st_.d[2], st_.d[3]}, 1.0, 1.0};  // a unit quaternion: w = r = 1
  const Quat q = st_.enu(false);
  qe_[0] = q.w(), qe_[1] = q.x(), qe_[2] = q.y(), qe_[3] = q.z();
}

// update()'s body, inlined into run_batch's loop (no virtual call per sample).
inline void Madgwick::step(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  if (!st_.started) {
    st_.start(a, m);
    start_double();
  }
  if (f32_) {
    float mf[3];
    if (m) mf[0] = static_cast<float>(m->x()), mf[1] = static_cast<float>(m->y()), mf[2] = static_cast<float>(m->z());
    madgwick_step<float>(st_.f, float(g.x()), float(g.y()), float(g.z()), float(a.x()), float(a.y()), float(a.z()),
                         m ? mf : nullptr, float(p_.beta), float(b_scale_), float(dt));
  } else if (m != nullptr) {  // mag_or_null: |m| > 0
    madgwick_step_d<true>(ds_, qe_, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), m->data(), p_.beta, b_scale_, dt);
  } else {
    madgwick_step_d<false>(ds_, qe_, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), nullptr, p_.beta, b_scale_, dt);
  }
}

void Madgwick::update(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) { step(g, a, mag_b, dt); }

FilterOutput Madgwick::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  FilterOutput out = begin_run(s, with_q, with_angle);
  const bool mag = uses_mag() && s.has_mag;
  const auto emit = [&](const Quat& q) {
    if (with_q) out.q_eb.push_back(q);
    if (with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(q, conv_)));  // Filter3D::angle()
  };
  std::size_t k = 0;
  for (; k < s.size() && (f32_ || !st_.started); ++k) {  // float32, and the start (TRIAD) sample
    step(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    if (with_q || with_angle) emit(Madgwick::q_eb());
  }
  // The double path with its state in locals: through the member it would be stored and reloaded
  // every sample (the compiler cannot rule out aliasing with the series), on the dependency chain.
  MadgwickDoubleState ds = ds_;
  double q[4] = {qe_[0], qe_[1], qe_[2], qe_[3]};
  for (; k < s.size(); ++k) {
    const Vec3& g = s.gyr_b[k];
    const Vec3& a = s.acc_b[k];
    const Vec3* m = mag_or_null(mag ? &s.mag_b[k] : nullptr);
    const double dt = s.t_s[k] - s.t_s[k - 1];  // s.dt(k), k >= 1
    if (m != nullptr) {
      madgwick_step_d<true>(ds, q, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), m->data(), p_.beta, b_scale_, dt);
    } else {
      madgwick_step_d<false>(ds, q, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), nullptr, p_.beta, b_scale_, dt);
    }
    if (with_q || with_angle) emit(Quat(q[0], q[1], q[2], q[3]));  // q_eb()
  }
  ds_ = ds;
  for (int i = 0; i < 4; ++i) qe_[i] = q[i];
  return out;
}

Quat Madgwick::q_eb() const { return f32_ ? st_.enu(true) : Quat(qe_[0], qe_[1], qe_[2], qe_[3]); }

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
