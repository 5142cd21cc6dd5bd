#include "algorithms/fusion/madgwick.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "algorithms/core/isa_levels.hpp"

namespace imubench {

namespace {
const Quat kZ90(std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5));

// One filter step in precision T; q in the native frame, a/m raw (normalised here).
template <class T>
[[gnu::always_inline]] inline void madgwick_step(T q[4], T gx, T gy, T gz, T ax, T ay, T az, const T* m, T beta, T b_scale, T dt) {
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
    // Accelerometer residual f_g = R(q)ᵀe_z − â and its Jacobian rows (ICORR 2011).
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

// 2^−⌊e/2⌋ for 2^e ≤ x < 2^(e+1), x normal and positive: an exact power of two F with
// 1 ≤ F √x < 2, from the exponent bits alone (a few integer operations beside the square root).
[[gnu::always_inline]] inline double pow2_near_inverse_sqrt(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  const std::int64_t e = static_cast<std::int64_t>((b >> 52) & 0x7ff) - 1023;
  const std::uint64_t f = static_cast<std::uint64_t>(1023 - (e >> 1)) << 52;
  double r;
  std::memcpy(&r, &f, sizeof r);
  return r;
}

// ½ Jᵀf at n for the residual pairs of both references: f_z pairs with e_z (gravity, and the field's
// vertical part), f_x with e_x (the field's horizontal part). For a unit reference d and residual f
// the paper's rows are ½ Jᵀf = [v·(f × d); n0 (f × d) + d (v·f) + f (v·d) − 2 (d·f) v], n = [n0, v],
// linear in n (so evaluated at the unnormalised state) and in f (so the two field components pair
// with the same residual: b_x e_x and b_z e_z).
struct Grad4 {
  double s0, s1, s2, s3;
};
[[gnu::always_inline]] inline Grad4 gradient_pairs(const double n[4], const double fz[3], const double fx[3]) {
  const double n0 = n[0], n1 = n[1], n2 = n[2], n3 = n[3];
  return {(n1 * fz[1] - n2 * fz[0]) + (n2 * fx[2] - n3 * fx[1]),
          ((n0 * fz[1] + n3 * fz[0]) - (2.0 * n1) * fz[2]) + (n2 * fx[1] + n3 * fx[2]),
          ((n3 * fz[1] - n0 * fz[0]) - (2.0 * n2) * fz[2]) + ((n0 * fx[2] + n1 * fx[1]) - (2.0 * n2) * fx[0]),
          (n1 * fz[0] + n2 * fz[1]) + ((n1 * fx[2] - n0 * fx[1]) - (2.0 * n3) * fx[0])};
}

// The double-precision step: the same equations, arranged so that one sample costs a short chain of
// dependent operations (each sample's q feeds the next; the square roots and the division dominate
// it). Exact arithmetic throughout (no approximate reciprocal square root, no float); numbers agree
// with the textbook step to round-off (tests/fusion/test_speed_paths.cpp). The arrangement:
//  - Homogeneous state: st.n ∝ q is never divided by its norm on the chain. With N = |n|², the
//    rows of N R(q) are quadratic forms of n (U, V, T: first, second, third row), so the textbook
//    residuals are f_g = T/N − â and f_b = (b'_x U + b'_z T)/N² − m̂, b' = N b.
//  - No normalisation of a and m: with raw a, m the field reference is b = b_s [h, 0, H_z],
//    h = √(H_x² + H_y²), H = N R(q) m (= |m| N b'), and the pairs are scaled to |a| |m|² N³:
//    f_z = |m|² (|a| N² T − N³ a) + |a| b_z f_b and f_x = |a| b_x f_b with f_b = b_x U + b_z T − N² m.
//    ∇/|∇| is unchanged; |a| is the only root of the inputs.
//  - The gradient in the vector form of gradient_pairs, linear in f: split by powers of h (h² is
//    known before its root), ∇ = A + h B with A, B formed while the root runs.
//  - q + q̇ dt times |∇| F (F an exact power of two near 1/|∇|) instead of a division by |∇|.
//  - The next step's N and r = 1/|n| with the unit output q_z(+90°) ⊗ r n (ENU) at the end.
// The mode is a template argument (Marg: m non-null with |m| > 0, chosen per sample);
// float32 keeps the C code's order (madgwick_step above). Always inlined: as a call, its dozen
// arguments and the state cross the call boundary in memory (measured 4 ns per sample slower).
template <bool Marg>
[[gnu::always_inline]] inline void madgwick_step_d(MadgwickDoubleState& st, double q_enu[4], double gx, double gy,
                                                   double gz, double ax, double ay, double az, const double* m,
                                                   double beta, double b_scale, double dt) {
  const double* n = st.n;
  const double n0 = n[0], n1 = n[1], n2 = n[2], n3 = n[3], N = st.N;
  const double an2 = ax * ax + ay * ay + az * az;
  Grad4 s{0.0, 0.0, 0.0, 0.0};
  double sn2 = 0.0;
  if (an2 > 0.0) {
    const double p00 = n0 * n0, p01 = n0 * n1, p02 = n0 * n2, p03 = n0 * n3, p11 = n1 * n1, p12 = n1 * n2,
                 p13 = n1 * n3, p22 = n2 * n2, p23 = n2 * n3, p33 = n3 * n3;
    const double T0 = 2.0 * (p13 - p02), T1 = 2.0 * (p01 + p23), T2 = (p00 + p33) - (p11 + p22);
    if constexpr (Marg) {
      const double mx = m[0], my = m[1], mz = m[2], mn2 = mx * mx + my * my + mz * mz;
      const double sa = std::sqrt(an2);
      const double U0 = (p00 + p11) - (p22 + p33), U1 = 2.0 * (p12 - p03), U2 = 2.0 * (p13 + p02);
      const double V0 = 2.0 * (p12 + p03), V1 = (p00 + p22) - (p11 + p33), V2 = 2.0 * (p23 - p01);
      const double Hx = U0 * mx + U1 * my + U2 * mz, Hy = V0 * mx + V1 * my + V2 * mz;
      const double H2 = Hx * Hx + Hy * Hy;
      const double bz = b_scale * (T0 * mx + T1 * my + T2 * mz);
      const double N2 = N * N, N3 = N2 * N;
      // f_b = h W + Z with W = b_s U, Z = b_z T − N² m.
      const double W0 = b_scale * U0, W1 = b_scale * U1, W2 = b_scale * U2;
      const double Z0 = bz * T0 - N2 * mx, Z1 = bz * T1 - N2 * my, Z2 = bz * T2 - N2 * mz;
      const double abz = sa * bz, sbs = sa * b_scale, sbh = sbs * H2;
      // f_z = mn2 (|a| N² T − N³ a) + |a| b_z (h W + Z) and f_x = |a| b_s h (h W + Z) as f⁰ + h f¹.
      const double aN2 = sa * N2;
      const double z0[3] = {mn2 * (aN2 * T0 - N3 * ax) + abz * Z0, mn2 * (aN2 * T1 - N3 * ay) + abz * Z1,
                            mn2 * (aN2 * T2 - N3 * az) + abz * Z2};
      const double x0[3] = {sbh * W0, sbh * W1, sbh * W2};
      const double z1[3] = {abz * W0, abz * W1, abz * W2};
      const double x1[3] = {sbs * Z0, sbs * Z1, sbs * Z2};
      const Grad4 A = gradient_pairs(n, z0, x0), B = gradient_pairs(n, z1, x1);
      const double h = std::sqrt(H2);
      s = {A.s0 + h * B.s0, A.s1 + h * B.s1, A.s2 + h * B.s2, A.s3 + h * B.s3};
    } else {
      // IMU: one pair, scaled to |a| N: |a| T − N a.
      const double sa = std::sqrt(an2);
      const double fz[3] = {sa * T0 - N * ax, sa * T1 - N * ay, sa * T2 - N * az}, fx[3] = {0.0, 0.0, 0.0};
      s = gradient_pairs(n, fz, fx);
    }
    sn2 = (s.s0 * s.s0 + s.s1 * s.s1) + (s.s2 * s.s2 + s.s3 * s.s3);
  }
  // q + q̇ dt, times |n|: r (n + ½ dt n ⊗ ω) − β dt ∇/|∇|.
  const double r = st.r, hdt = 0.5 * dt;
  gx *= hdt, gy *= hdt, gz *= hdt;
  double g0 = r * (n0 - (n1 * gx + n2 * gy + n3 * gz));
  double g1 = r * (n1 + (n0 * gx + n2 * gz - n3 * gy));
  double g2 = r * (n2 + (n0 * gy - n1 * gz + n3 * gx));
  double g3 = r * (n3 + (n0 * gz + n1 * gy - n2 * gx));
  if (sn2 > 0.0) {
    // |∇| (q + q̇ dt) scaled by an exact power of two F ≈ 1/|∇|: no division on the chain.
    const double F = pow2_near_inverse_sqrt(sn2), l = std::sqrt(sn2), bF = beta * dt * F;
    g0 = l * (F * g0) - bF * s.s0, g1 = l * (F * g1) - bF * s.s1, g2 = l * (F * g2) - bF * s.s2, g3 = l * (F * g3) - bF * s.s3;
  }
  const double Nn = (g0 * g0 + g1 * g1) + (g2 * g2 + g3 * g3);
  st.n[0] = g0, st.n[1] = g1, st.n[2] = g2, st.n[3] = g3;
  st.N = Nn;
  st.r = 1.0 / std::sqrt(Nn);
  // The unit output in ENU, q_z(+90°) ⊗ r n = (r/√2) [n0 − n3, n1 − n2, n2 + n1, n3 + n0], folded
  // into the scaling (q_eb() then returns it without a quaternion product).
  const double cr = kZ90.w() * st.r;
  q_enu[0] = cr * (g0 - g3), q_enu[1] = cr * (g1 - g2), q_enu[2] = cr * (g2 + g1), q_enu[3] = cr * (g3 + g0);
}
}  // namespace

Descriptor Madgwick::describe() {
  Descriptor d;
  d.bench_batch = true;
  // BROAD's C code's form at BROAD's TAGP, from the example code's start.
  d.bench.push_back(
      {"",
       {{"beta", 0.12}, {"mag_ref", std::string("xio2011")}, {"precision", std::string("float32")}, {"init", std::string("broad_example")}},
       "broad"});
  return d;
}

const ParamTable<Madgwick::Params>& Madgwick::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_XIO_COMMON_FIELDS(Params), real<Params>("beta", &Params::beta, 0.0, 100.0, "rad/s", "gradient step beta; default 0.1"),
      choice<Params>("mag_ref", &Params::mag_ref, {{"correct", Params::MagRef::correct}, {"xio2011", Params::MagRef::xio2011}},
                     "correct (default) or xio2011: the C code's half-size field reference (BROAD regression)")};
  return t;
}

Madgwick::Madgwick(const Params& p)
    : Filter3D(p),
      p_(p),
      b_scale_(p.mag_ref == Params::MagRef::xio2011 ? 0.5 : 1.0),
      f32_(p.precision == Params::Precision::float32),
      st_(p.init) {}

void NativeAttitude::set_native(const Quat& q) {
  d[0] = q.w(), d[1] = q.x(), d[2] = q.y(), d[3] = q.z();
  for (int i = 0; i < 4; ++i) f[i] = static_cast<float>(d[i]);
}

void NativeAttitude::set(const Quat& q_enu) { set_native(enu_to_nwu(q_enu)); }

void NativeAttitude::reset(const Quat* initial_enu) {
  set_native(Quat::Identity());
  started = initial_enu != nullptr || init == XioInit::identity;
  if (initial_enu != nullptr) set(initial_enu->normalized());
}

void NativeAttitude::start(const Vec3& a, const Vec3* m) {
  if (started) return;
  started = true;
  if (init == XioInit::broad_example && m != nullptr) {
    const Vec3 x = a.cross(-*m).cross(a), y = a.cross(x);
    Mat3 r;
    r.col(0) = x.normalized(), r.col(1) = y.normalized(), r.col(2) = a.normalized();
    set_native(Quat(r).normalized());
    return;
  }
  set(quat_from_acc_mag(a, m));
}

Quat NativeAttitude::enu(bool f32) const {
  return nwu_to_enu(f32 ? Quat(f[0], f[1], f[2], f[3]) : Quat(d[0], d[1], d[2], d[3]));
}

void Madgwick::reset(double /*fs_hz*/, const Quat* initial) {
  st_.reset(initial);
  start_double();
}

void Madgwick::start_double() {
  ds_ = {{st_.d[0], st_.d[1], st_.d[2], st_.d[3]}, 1.0, 1.0};  // a unit quaternion: N = r = 1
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

namespace {
/// What the batch loops need besides the series and the state.
struct LoopArgs {
  bool mag, with_q, with_angle;
  double beta, b_scale;
  LimbConvention conv;
};

// run_batch's double path from sample k on, with the state in locals: through the members it would be
// stored and reloaded every sample (the compiler cannot rule out aliasing with the series), on the
// dependency chain.
[[gnu::always_inline]] inline void double_loop(MadgwickDoubleState& ds_io, double* q_io, const ImuSeries& s, std::size_t k,
                                               const LoopArgs& a, FilterOutput& out) {
  MadgwickDoubleState ds = ds_io;
  double q[4] = {q_io[0], q_io[1], q_io[2], q_io[3]};
  for (; k < s.size(); ++k) {
    const Vec3& g = s.gyr_b[k];
    const Vec3& acc = s.acc_b[k];
    const double dt = s.t_s[k] - s.t_s[k - 1];  // s.dt(k), k >= 1
    if (a.mag && s.mag_b[k].squaredNorm() > 0.0) {  // Filter3D::mag_or_null
      madgwick_step_d<true>(ds, q, g.x(), g.y(), g.z(), acc.x(), acc.y(), acc.z(), s.mag_b[k].data(), a.beta, a.b_scale, dt);
    } else {
      madgwick_step_d<false>(ds, q, g.x(), g.y(), g.z(), acc.x(), acc.y(), acc.z(), nullptr, a.beta, a.b_scale, dt);
    }
    const Quat qk(q[0], q[1], q[2], q[3]);  // q_eb()
    if (a.with_q) out.q_eb.push_back(qk);
    if (a.with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(qk, a.conv)));  // Filter3D::angle()
  }
  ds_io = ds;
  for (int i = 0; i < 4; ++i) q_io[i] = q[i];
}

// run_batch's float32 path (the C code's form) from sample k on, the state in locals as double_loop.
[[gnu::always_inline]] inline void float_loop(float* q_io, const ImuSeries& s, std::size_t k, const LoopArgs& a, FilterOutput& out) {
  float q[4] = {q_io[0], q_io[1], q_io[2], q_io[3]};
  const float beta = static_cast<float>(a.beta), b_scale = static_cast<float>(a.b_scale);
  for (; k < s.size(); ++k) {
    const Vec3& g = s.gyr_b[k];
    const Vec3& acc = s.acc_b[k];
    const float dt = static_cast<float>(s.t_s[k] - s.t_s[k - 1]);  // s.dt(k), k >= 1
    const bool m = a.mag && s.mag_b[k].squaredNorm() > 0.0;        // Filter3D::mag_or_null
    float mf[3] = {0.0f, 0.0f, 0.0f};
    if (m) mf[0] = float(s.mag_b[k].x()), mf[1] = float(s.mag_b[k].y()), mf[2] = float(s.mag_b[k].z());
    madgwick_step<float>(q, float(g.x()), float(g.y()), float(g.z()), float(acc.x()), float(acc.y()), float(acc.z()), m ? mf : nullptr,
                         beta, b_scale, dt);
    const Quat qk = nwu_to_enu(Quat(q[0], q[1], q[2], q[3]));  // q_eb()
    if (a.with_q) out.q_eb.push_back(qk);
    if (a.with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(qk, a.conv)));  // Filter3D::angle()
  }
  for (int i = 0; i < 4; ++i) q_io[i] = q[i];
}

// The loops built for each x86-64 level (core/isa_levels.hpp) and chosen once per process: the
// VEX encoding and the larger register file cut the copies and spills of the step (measured 35 → 31
// ns per sample, AVX-512 level). The arithmetic is scalar IEEE with -ffp-contract=off (no fused
// multiply-add), so every level gives the bits of the baseline streaming step
// (Madgwick.BatchPathEqualsStreamingBitwise runs the level this CPU picks).
using DoubleLoop = void (*)(MadgwickDoubleState&, double*, const ImuSeries&, std::size_t, const LoopArgs&, FilterOutput&);
using FloatLoop = void (*)(float*, const ImuSeries&, std::size_t, const LoopArgs&, FilterOutput&);
#define IMUBENCH_MADGWICK_LOOPS(LEVEL, ATTR)                                                                              \
  ATTR void double_loop_##LEVEL(MadgwickDoubleState& ds, double* q, const ImuSeries& s, std::size_t k, const LoopArgs& a, \
                                FilterOutput& out) {                                                                      \
    double_loop(ds, q, s, k, a, out);                                                                                     \
  }                                                                                                                       \
  ATTR void float_loop_##LEVEL(float* q, const ImuSeries& s, std::size_t k, const LoopArgs& a, FilterOutput& out) {       \
    float_loop(q, s, k, a, out);                                                                                          \
  }
IMUBENCH_MADGWICK_LOOPS(baseline, )
IMUBENCH_MADGWICK_LOOPS(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
IMUBENCH_MADGWICK_LOOPS(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#undef IMUBENCH_MADGWICK_LOOPS
}  // namespace

FilterOutput Madgwick::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  FilterOutput out = begin_run(s, with_q, with_angle);
  const bool mag = uses_mag() && s.has_mag;
  std::size_t k = 0;
  for (; k < s.size() && (k == 0 || !st_.started); ++k) {  // the start sample (TRIAD or init)
    step(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    const Quat q = Madgwick::q_eb();
    if (with_q) out.q_eb.push_back(q);
    if (with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(q, conv_)));  // Filter3D::angle()
  }
  static const DoubleLoop dloop = pick_level(double_loop_baseline, double_loop_x86_64_v3, double_loop_x86_64_v4);
  static const FloatLoop floop = pick_level(float_loop_baseline, float_loop_x86_64_v3, float_loop_x86_64_v4);
  const LoopArgs args{mag, with_q, with_angle, p_.beta, b_scale_, conv_};
  if (k < s.size()) f32_ ? floop(st_.f, s, k, args, out) : dloop(ds_, qe_, s, k, args, out);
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
