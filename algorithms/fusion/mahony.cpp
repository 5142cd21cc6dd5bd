#include "algorithms/fusion/mahony.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>
#include <typeinfo>

#include "algorithms/core/isa_levels.hpp"
#include "algorithms/core/lane_vector.hpp"
#include "algorithms/fusion/madgwick.hpp"

namespace imubench {

namespace {
// One step: the state (q, integral) and the gains in T, the sample in S, both one precision (float32
// or double), or T a vector of parameter lanes (core/lane_vector.hpp, Mahony::run_lanes) over a
// double sample that every lane shares; O supplies lift (S -> T), sqrt (correctly rounded in T) and select
// (c ? a : b per lane), so the lanes perform this function's operations. The evaluation order is
// the widely copied C code's (x-io 2011: half vectors, reciprocal-square-root normalisation, gains
// doubled, a fixed sample period), because in float32 the published BROAD numbers depend on it at
// the 0.01 deg level; in double the order is immaterial. two_kp = 2 Kp and two_ki = 2 Ki multiply
// the half errors, so the law is e = 2 half_e.
template <class T, class S, class O>
[[gnu::always_inline]] inline void mahony_step(T q[4], T integral[3], S sgx, S sgy, S sgz, S ax, S ay, S az, const S* m, T two_kp, T two_ki,
                                               S dt) {
  const S half = S(0.5), two = S(2), one = S(1);
  T q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  T gx = O::lift(sgx), gy = O::lift(sgy), gz = O::lift(sgz);
  if (!(ax == S(0) && ay == S(0) && az == S(0))) {
    S r = one / std::sqrt(ax * ax + ay * ay + az * az);
    ax *= r, ay *= r, az *= r;
    T hex, hey, hez;
    if (m != nullptr) {
      S mx = m[0], my = m[1], mz = m[2];
      r = one / std::sqrt(mx * mx + my * my + mz * mz);
      mx *= r, my *= r, mz *= r;
      const T q0q0 = q0 * q0, q0q1 = q0 * q1, q0q2 = q0 * q2, q0q3 = q0 * q3, q1q1 = q1 * q1, q1q2 = q1 * q2,
              q1q3 = q1 * q3, q2q2 = q2 * q2, q2q3 = q2 * q3, q3q3 = q3 * q3;
      // h = R(q) m̂ and b = [√(h_x² + h_y²), 0, h_z] (full size: Mahony's code has no halving bug).
      const T hx = two * (mx * (half - q2q2 - q3q3) + my * (q1q2 - q0q3) + mz * (q1q3 + q0q2));
      const T hy = two * (mx * (q1q2 + q0q3) + my * (half - q1q1 - q3q3) + mz * (q2q3 - q0q1));
      const T bx = O::sqrt(hx * hx + hy * hy);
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
    // Ki > 0: the integral term; else no wind-up while it is off (integral 0, the rate unchanged).
    const auto on = two_ki > S(0);
    integral[0] = O::select(on, integral[0] + two_ki * hex * dt, O::lift(S(0)));
    integral[1] = O::select(on, integral[1] + two_ki * hey * dt, O::lift(S(0)));
    integral[2] = O::select(on, integral[2] + two_ki * hez * dt, O::lift(S(0)));
    gx = O::select(on, gx + integral[0], gx), gy = O::select(on, gy + integral[1], gy), gz = O::select(on, gz + integral[2], gz);
    gx += two_kp * hex, gy += two_kp * hey, gz += two_kp * hez;
  }
  const S hdt = half * dt;
  gx *= hdt, gy *= hdt, gz *= hdt;
  const T a0 = q0, a1 = q1, a2 = q2;
  q0 += -a1 * gx - a2 * gy - q3 * gz;
  q1 += a0 * gx + a2 * gz - q3 * gy;
  q2 += a0 * gy - a1 * gz + q3 * gx;
  q3 += a0 * gz + a1 * gy - a2 * gx;
  const T r = one / O::sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  q[0] = q0 * r, q[1] = q1 * r, q[2] = q2 * r, q[3] = q3 * r;
}

// mahony_step's operations on one filter of precision T.
template <class T>
struct ScalarOps {
  static T lift(T x) { return x; }
  static T sqrt(T x) { return std::sqrt(x); }
  static T select(bool c, T a, T b) { return c ? a : b; }
};
}  // namespace

Descriptor Mahony::describe() {
  Descriptor d;
  d.lane_params = {"kp", "ki"};  // parameter lanes of the double form (run_lanes)
  d.bench_batch = true;          // the double batch loop, beside its lanes
  // BROAD's C code's form at BROAD's TAGP, from the example code's start.
  d.bench.push_back(
      {"", {{"kp", 0.74}, {"ki", 0.0012}, {"precision", std::string("float32")}, {"init", std::string("broad_example")}}, "broad"});
  return d;
}

const ParamTable<Mahony::Params>& Mahony::param_table() {
  static const ParamTable<Params> t{IMUBENCH_XIO_COMMON_FIELDS(Params),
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

namespace {
// One sample in precision T on the state (q, integral) from SI inputs; m == nullptr: no magnetometer.
// dt_fixed > 0: the C code's fixed period (float32), else the sample's own dt.
template <class T>
[[gnu::always_inline]] inline void mahony_sample(T q[4], T integral[3], const Vec3& g, const Vec3& a, const Vec3* m, T two_kp, T two_ki,
                                                 T dt_fixed, double dt) {
  T mt[3];
  if (m) mt[0] = T(m->x()), mt[1] = T(m->y()), mt[2] = T(m->z());
  mahony_step<T, T, ScalarOps<T>>(q, integral, T(g.x()), T(g.y()), T(g.z()), T(a.x()), T(a.y()), T(a.z()), m ? mt : nullptr, two_kp, two_ki,
                                  dt_fixed > T(0) ? dt_fixed : T(dt));
}

/// What the batch loop needs besides the series and the state.
struct LoopArgs {
  bool mag, with_q, with_angle;
  double kp, ki;
  float dt_f32;
  LimbConvention conv;
};

// run_batch from sample k on with the state (q, integral) in locals: through the members it would
// be stored and reloaded every sample, on the dependency chain.
template <class T>
[[gnu::always_inline]] inline void mahony_loop(T* q_io, T* i_io, const ImuSeries& s, std::size_t k, const LoopArgs& a, FilterOutput& out) {
  T q[4] = {q_io[0], q_io[1], q_io[2], q_io[3]}, integral[3] = {i_io[0], i_io[1], i_io[2]};
  const T two_kp = T(2) * T(a.kp), two_ki = T(2) * T(a.ki), dt_fixed = std::is_same_v<T, float> ? T(a.dt_f32) : T(0);
  for (; k < s.size(); ++k) {
    const Vec3* m = a.mag && s.mag_b[k].squaredNorm() > 0.0 ? &s.mag_b[k] : nullptr;  // Filter3D::mag_or_null
    mahony_sample<T>(q, integral, s.gyr_b[k], s.acc_b[k], m, two_kp, two_ki, dt_fixed, s.t_s[k] - s.t_s[k - 1]);
    const Quat qk = nwu_to_enu(Quat(q[0], q[1], q[2], q[3]));  // q_eb()
    if (a.with_q) out.q_eb.push_back(qk);
    if (a.with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(qk, a.conv)));  // Filter3D::angle()
  }
  for (int i = 0; i < 4; ++i) q_io[i] = q[i];
  for (int i = 0; i < 3; ++i) i_io[i] = integral[i];
}

// The loops built for each x86-64 level (core/isa_levels.hpp) and chosen once per process; scalar
// IEEE arithmetic with -ffp-contract=off, so every level gives the bits of update().
template <class T>
using MahonyLoop = void (*)(T*, T*, const ImuSeries&, std::size_t, const LoopArgs&, FilterOutput&);
#define IMUBENCH_MAHONY_LOOPS(LEVEL, ATTR)                                                                             \
  template <class T>                                                                                                   \
  ATTR void mahony_loop_##LEVEL(T* q, T* i, const ImuSeries& s, std::size_t k, const LoopArgs& a, FilterOutput& out) { \
    mahony_loop<T>(q, i, s, k, a, out);                                                                                \
  }
IMUBENCH_MAHONY_LOOPS(baseline, )
IMUBENCH_MAHONY_LOOPS(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
IMUBENCH_MAHONY_LOOPS(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#undef IMUBENCH_MAHONY_LOOPS

template <class T>
MahonyLoop<T> pick_loop() {
  return pick_level<MahonyLoop<T>>(mahony_loop_baseline<T>, mahony_loop_x86_64_v3<T>, mahony_loop_x86_64_v4<T>);
}
}  // namespace

void Mahony::update(const Vec3& g, const Vec3& a, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  st_.start(a, m);
  if (f32_)
    mahony_sample<float>(st_.f, if_, g, a, m, 2.0f * float(p_.kp), 2.0f * float(p_.ki), dt_f32_, dt);
  else
    mahony_sample<double>(st_.d, i_, g, a, m, 2.0 * p_.kp, 2.0 * p_.ki, 0.0, dt);
}

FilterOutput Mahony::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  FilterOutput out = begin_run(s, with_q, with_angle);
  const bool mag = uses_mag() && s.has_mag;
  if (s.size() == 0) return out;
  // The first sample through update() (it starts the attitude: TRIAD or init).
  update(s.gyr_b[0], s.acc_b[0], mag ? &s.mag_b[0] : nullptr, s.dt(0));
  if (with_q) out.q_eb.push_back(Mahony::q_eb());
  if (with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(Mahony::q_eb(), conv_)));  // Filter3D::angle()
  static const MahonyLoop<float> floop = pick_loop<float>();
  static const MahonyLoop<double> dloop = pick_loop<double>();
  const LoopArgs args{mag, with_q, with_angle, p_.kp, p_.ki, dt_f32_, conv_};
  f32_ ? floop(st_.f, if_, s, 1, args, out) : dloop(st_.d, i_, s, 1, args, out);
  return out;
}

namespace {
// mahony_step's operations on kParamLanes filters at once (core/lane_vector.hpp).
struct LaneOps {
  IMUBENCH_LANE_INLINE static lanes::V lift(double x) { return lanes::splat(x); }
  IMUBENCH_LANE_INLINE static lanes::V sqrt(lanes::V x) { return lanes::sqrt_lanes(x); }
  IMUBENCH_LANE_INLINE static lanes::V select(lanes::LaneMask c, lanes::V a, lanes::V b) { return c ? a : b; }
};

// mahony_loop's double path over samples [k0, k1) for every lane, the state (qd, id) read and written
// back; q after sample k to qs[(4 (k − k0) + c) W + l].
IMUBENCH_LANE_INLINE void mahony_lanes_loop(double* qd, double* id, const ImuSeries& s, std::size_t k0, std::size_t k1, bool mag,
                                            const double* kp, const double* ki, double* qs) {
  using lanes::V;
  constexpr std::size_t W = lanes::W;
  V q[4], integral[3], two_kp, two_ki;
  std::memcpy(q, qd, sizeof q), std::memcpy(integral, id, sizeof integral);
  std::memcpy(&two_kp, kp, sizeof two_kp), std::memcpy(&two_ki, ki, sizeof two_ki);
  two_kp = 2.0 * two_kp, two_ki = 2.0 * two_ki;
  for (std::size_t k = k0; k < k1; ++k) {
    const Vec3* m = mag && s.mag_b[k].squaredNorm() > 0.0 ? &s.mag_b[k] : nullptr;  // Filter3D::mag_or_null
    const double mt[3] = {m ? m->x() : 0.0, m ? m->y() : 0.0, m ? m->z() : 0.0};
    const Vec3 &g = s.gyr_b[k], &a = s.acc_b[k];
    mahony_step<V, double, LaneOps>(q, integral, g.x(), g.y(), g.z(), a.x(), a.y(), a.z(), m ? mt : nullptr, two_kp, two_ki,
                                    s.t_s[k] - s.t_s[k - 1]);
    std::memcpy(qs + 4 * (k - k0) * W, q, sizeof q);
  }
  std::memcpy(qd, q, sizeof q), std::memcpy(id, integral, sizeof integral);
}

#define IMUBENCH_MAHONY_LANES(LEVEL, ATTR)                                                                                             \
  ATTR void mahony_lanes_##LEVEL(double* q, double* i, const ImuSeries& s, std::size_t k0, std::size_t k1, bool mag, const double* kp, \
                                 const double* ki, double* qs) {                                                                       \
    mahony_lanes_loop(q, i, s, k0, k1, mag, kp, ki, qs);                                                                               \
  }
IMUBENCH_MAHONY_LANES(baseline, )
IMUBENCH_MAHONY_LANES(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
IMUBENCH_MAHONY_LANES(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#undef IMUBENCH_MAHONY_LANES

using MahonyLanes = void (*)(double*, double*, const ImuSeries&, std::size_t, std::size_t, bool, const double*, const double*, double*);
MahonyLanes lanes_at(IsaLevel level) {
  if (level == IsaLevel::x86_64_v4 && cpu_runs(level)) return mahony_lanes_x86_64_v4;
  if (level == IsaLevel::x86_64_v3 && cpu_runs(level)) return mahony_lanes_x86_64_v3;
  return mahony_lanes_baseline;
}
}  // namespace

bool Mahony::shares_lanes_with(const Mahony& o) const {
  return typeid(o) == typeid(Mahony) && !o.f32_ && o.uses_mag() == uses_mag() && o.conv_ == conv_ && o.p_.init == p_.init;
}

std::vector<FilterOutput> Mahony::run_lanes(const std::vector<OrientationFilter*>& lanes, const ImuSeries& s, bool with_q,
                                            bool with_angle) {
  std::vector<Mahony*> f;
  for (OrientationFilter* l : lanes) {
    auto* m = dynamic_cast<Mahony*>(l);
    if (m == nullptr || f32_ || !shares_lanes_with(*m) || s.size() == 0) return OrientationFilter::run_lanes(lanes, s, with_q, with_angle);
    f.push_back(m);
  }
  constexpr std::size_t W = kParamLanes;
  const bool mag = uses_mag() && s.has_mag;
  std::vector<FilterOutput> out;
  constexpr std::size_t kChunk = 1024;  // samples per kernel call: the attitudes in flight stay small
  std::vector<double> qs(4 * W * kChunk);
  const MahonyLanes run = lanes_at(param_lane_level());
  for (std::size_t c = 0; c < f.size(); c += W) {
    const std::size_t n = std::min(W, f.size() - c);
    double q[4 * W], integral[3 * W], kp[W], ki[W];
    for (std::size_t l = 0; l < W; ++l) {
      Mahony& m = *f[c + (l < n ? l : 0)];  // the padding lanes copy the batch's first
      if (l < n) {                          // run_batch's start: the first sample through update()
        FilterOutput& o = out.emplace_back(m.begin_run(s, with_q, with_angle));
        m.update(s.gyr_b[0], s.acc_b[0], mag ? &s.mag_b[0] : nullptr, s.dt(0));
        if (with_q) o.q_eb.push_back(m.q_eb());
        if (with_angle) o.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(m.q_eb(), conv_)));
      }
      for (int i = 0; i < 4; ++i) q[i * W + l] = m.st_.d[i];
      for (int i = 0; i < 3; ++i) integral[i * W + l] = m.i_[i];
      kp[l] = m.p_.kp, ki[l] = m.p_.ki;
    }
    for (std::size_t k0 = 1; k0 < s.size(); k0 += kChunk) {
      const std::size_t k1 = std::min(s.size(), k0 + kChunk);
      run(q, integral, s, k0, k1, mag, kp, ki, qs.data());
      for (std::size_t l = 0; l < n; ++l) {
        FilterOutput& o = out[c + l];
        for (std::size_t k = k0; k < k1; ++k) {
          const double* qk = &qs[4 * (k - k0) * W + l];
          const Quat e = nwu_to_enu(Quat(qk[0], qk[W], qk[2 * W], qk[3 * W]));  // q_eb()
          if (with_q) o.q_eb.push_back(e);
          if (with_angle) o.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(e, conv_)));  // Filter3D::angle()
        }
      }
    }
  }
  return out;
}

Quat Mahony::q_eb() const { return st_.enu(f32_); }

Mahony::Internals Mahony::internals() const {
  if (f32_) return {Vec3(double(if_[0]), double(if_[1]), double(if_[2]))};
  return {Vec3(i_[0], i_[1], i_[2])};
}

}  // namespace imubench
