#include "algorithms/fusion/fusion_ahrs.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "algorithms/core/isa_levels.hpp"
#include "algorithms/fusion/madgwick.hpp"

namespace imubench {

namespace {
constexpr float kStartupGain = 10.0f;   // the library's gain at t = 0
constexpr float kStartupPeriod = 3.0f;  // s, length of the ramp down to `gain`
constexpr double kG = 9.81;             // m/s² per g: the library takes the accelerometer in g

void cross(const float a[3], const float b[3], float out[3]) {
  const float x = a[1] * b[2] - a[2] * b[1];
  const float y = a[2] * b[0] - a[0] * b[2];
  const float z = a[0] * b[1] - a[1] * b[0];
  out[0] = x, out[1] = y, out[2] = z;
}
float dot(const float a[3], const float b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
bool is_zero(const float v[3]) { return v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f; }

// (½ sin θ)², the bound on |½ e|² of a feedback angle θ (deg); 0 = never rejected.
float rejection_threshold(double deg) {
  if (deg == 0.0) return FLT_MAX;
  const float h = 0.5f * std::sin(static_cast<float>(deg) * (static_cast<float>(kPi) / 180.0f));
  return h * h;
}
}  // namespace

Descriptor FusionAhrs::describe() {
  Descriptor d;
  d.bench_batch = true;
  d.bench.push_back({"", {}, "broad"});  // the library's defaults, against its C
  d.tests.proportional_gain = 0.5;       // its default gain, no bias state
  return d;
}

const ParamTable<FusionAhrs::Params>& FusionAhrs::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_3D_COMMON_FIELDS(Params),
      real<Params>("gain", &Params::gain, 0.0, 100.0, "", "gain after the 3 s start-up ramp; default 0.5"),
      real<Params>("gyroscope_range", &Params::gyroscope_range, 0.0, 1e5, "deg/s",
                   "rate that restarts the start-up ramp (x 0.98); default 0 = off"),
      real<Params>("acceleration_rejection", &Params::acceleration_rejection, 0.0, 180.0, "deg",
                   "feedback angle beyond which the accelerometer is ignored; default 90"),
      real<Params>("magnetic_rejection", &Params::magnetic_rejection, 0.0, 180.0, "deg",
                   "feedback angle beyond which the magnetometer is ignored; default 90"),
      real<Params>("recovery_trigger_period", &Params::recovery_trigger_period, 0.0, 1e4, "s",
                   "longest rejection before recovery; default 0 = rejection off"),
      choice<Params>("inverse_sqrt", &Params::inverse_sqrt,
                     {{"approximate", Params::InverseSqrt::approximate}, {"exact", Params::InverseSqrt::exact}},
                     "approximate: the library's fast inverse square root (default); exact: 1/sqrt")};
  return t;
}

FusionAhrs::FusionAhrs(const Params& p) : Filter3D(p), p_(p) {
  c_.gain = static_cast<float>(p.gain);
  c_.gyr_range_dps = p.gyroscope_range == 0.0 ? FLT_MAX : 0.98f * static_cast<float>(p.gyroscope_range);
  c_.ramp_step = (kStartupGain - c_.gain) / kStartupPeriod;
}

namespace {
// 1/√x: exactly, or as the library's default: halve and negate the exponent by integer arithmetic
// on the bits (the estimate), then one Newton step with coefficients tuned for the smallest
// relative error (the library's constants).
template <bool Approx>
[[gnu::always_inline]] inline float inv_sqrt(float x) {
  if constexpr (!Approx) {
    return 1.0f / std::sqrt(x);
  } else {
#if defined(__SSE2__)
    // The same integer operations in the vector unit: no round trip through a general register
    // (on the filter's dependency chain twice per sample).
    const __m128i i = _mm_sub_epi32(_mm_set1_epi32(0x5F1F1412), _mm_srai_epi32(_mm_castps_si128(_mm_set_ss(x)), 1));
    const float y = _mm_cvtss_f32(_mm_castsi128_ps(i));
#else
    std::int32_t i;
    std::memcpy(&i, &x, sizeof i);
    i = 0x5F1F1412 - (i >> 1);
    float y;
    std::memcpy(&y, &i, sizeof y);
#endif
    return y * (1.69000231f - 0.714158168f * x * y * y);
  }
}

// The feedback c × r, normalised when c and r are more than 90° apart.
template <bool Approx>
[[gnu::always_inline]] inline void feedback(const float c[3], const float r[3], float out[3]) {
  cross(c, r, out);
  if (dot(c, r) < 0.0f) {
    const float s = inv_sqrt<Approx>(dot(out, out));
    for (int i = 0; i < 3; ++i) out[i] *= s;
  }
}

// The output: q_ENU = q_z(+90°) ⊗ q_NWU (nwu_to_enu), normalised in double.
[[gnu::always_inline]] inline Quat enu_of(const float q[4]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r = std::sqrt(0.5) / std::sqrt(w * w + x * x + y * y + z * z);
  return Quat(r * (w - z), r * (x - y), r * (y + x), r * (z + w));
}
}  // namespace

void FusionAhrs::configure(double fs_hz) {
  c_.recovery_period = fs_hz > 0.0 ? static_cast<int>(std::lround(p_.recovery_trigger_period * fs_hz)) : 0;
  const bool off = p_.gain == 0.0 || c_.recovery_period == 0;
  c_.acc_threshold = off ? FLT_MAX : rejection_threshold(p_.acceleration_rejection);
  c_.mag_threshold = off ? FLT_MAX : rejection_threshold(p_.magnetic_rejection);
  c_.ts = fs_hz > 0.0 ? 1.0f / static_cast<float>(fs_hz) : 0.0f;
}

FusionAhrs::State FusionAhrs::restarted(const State& s, const Settings& c) {
  State r;
  std::copy(s.q, s.q + 4, r.q);
  r.acc.timeout = r.mag.timeout = c.recovery_period;
  return r;
}

void FusionAhrs::reset(double fs_hz, const Quat* initial) {
  configure(fs_hz);
  const Quat q = initial ? enu_to_nwu(initial->normalized()) : Quat::Identity();
  s_.q[0] = float(q.w()), s_.q[1] = float(q.x()), s_.q[2] = float(q.y()), s_.q[3] = float(q.z());
  s_ = restarted(s_, c_);
}

template <bool Approx>
[[gnu::always_inline]] inline void FusionAhrs::step(State& s, const Settings& c, bool six_d, const Vec3& gyr_b, const Vec3& acc_b,
                                                    const Vec3* mag_b, double dt) {
  const float g[3] = {float(rad2deg(gyr_b.x())), float(rad2deg(gyr_b.y())), float(rad2deg(gyr_b.z()))};
  const float a[3] = {float(acc_b.x() / kG), float(acc_b.y() / kG), float(acc_b.z() / kG)};
  const float ts = c.ts > 0.0f ? c.ts : float(dt);

  if (std::abs(g[0]) > c.gyr_range_dps || std::abs(g[1]) > c.gyr_range_dps || std::abs(g[2]) > c.gyr_range_dps) {
    s = restarted(s, c);
    s.angular_rate_recovery = true;
  }
  if (s.startup) {
    s.ramped_gain -= c.ramp_step * ts;
    if (s.ramped_gain < c.gain || c.gain == 0.0f) {
      s.ramped_gain = c.gain;
      s.startup = false;
      s.angular_rate_recovery = false;
    }
  }

  const float w = s.q[0], x = s.q[1], y = s.q[2], z = s.q[3];
  // ½ R(q)ᵀ e_z: the estimated direction of gravity (up) in body axes, half size.
  const float half_g[3] = {x * z - w * y, y * z + w * x, w * w - 0.5f + z * z};
  auto use = [&](Rejection& r, const float e[3], float threshold) {
    std::copy(e, e + 3, r.half_feedback);
    r.ignored = true;
    if (s.startup || dot(e, e) <= threshold) {
      r.ignored = false;
      r.trigger -= 9;
    } else {
      r.trigger += 1;
    }
    // Rejected for longer than the period: used anyway until the counter has run down to zero.
    if (r.trigger > r.timeout) {
      r.timeout = 0;
      r.ignored = false;
    } else {
      r.timeout = c.recovery_period;
    }
    r.trigger = std::clamp(r.trigger, 0, c.recovery_period);
    return !r.ignored;
  };
  float fb[3] = {0, 0, 0};
  s.acc.ignored = true;
  if (!is_zero(a)) {
    const float n = inv_sqrt<Approx>(dot(a, a));
    const float an[3] = {a[0] * n, a[1] * n, a[2] * n};
    float e[3];
    feedback<Approx>(an, half_g, e);
    if (use(s.acc, e, c.acc_threshold)) std::copy(e, e + 3, fb);
  }
  s.mag.ignored = true;
  if (mag_b != nullptr) {
    const float m[3] = {float(mag_b->x()), float(mag_b->y()), float(mag_b->z())};
    // ½ R(q)ᵀ e_y: the estimated west in body axes, half size.
    const float half_w[3] = {x * y + w * z, w * w - 0.5f + y * y, y * z - w * x};
    float west[3];
    cross(half_g, m, west);
    const float n = inv_sqrt<Approx>(dot(west, west));
    for (float& v : west) v *= n;
    float e[3];
    feedback<Approx>(west, half_w, e);
    if (use(s.mag, e, c.mag_threshold))
      for (int i = 0; i < 3; ++i) fb[i] += e[i];
  }

  // ½ ω (rad/s) plus the gain times the half feedback, integrated over one period.
  const float half_rad = 0.5f * (static_cast<float>(kPi) / 180.0f);
  float v[3];
  for (int i = 0; i < 3; ++i) v[i] = (g[i] * half_rad + fb[i] * s.ramped_gain) * ts;
  float q0 = w + (-x * v[0] - y * v[1] - z * v[2]);
  float q1 = x + (w * v[0] + y * v[2] - z * v[1]);
  float q2 = y + (w * v[1] - x * v[2] + z * v[0]);
  float q3 = z + (w * v[2] + x * v[1] - y * v[0]);
  const float r = inv_sqrt<Approx>(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  s.q[0] = q0 * r, s.q[1] = q1 * r, s.q[2] = q2 * r, s.q[3] = q3 * r;

  if (six_d && s.startup) {
    // Without a magnetometer the heading is held at zero during start-up.
    const float yaw = std::atan2(s.q[0] * s.q[3] + s.q[1] * s.q[2], 0.5f - s.q[2] * s.q[2] - s.q[3] * s.q[3]);
    const float ch = std::cos(0.5f * yaw), sh = -std::sin(0.5f * yaw);
    // (ch, 0, 0, sh) ⊗ q
    q0 = ch * s.q[0] - sh * s.q[3], q1 = ch * s.q[1] - sh * s.q[2], q2 = ch * s.q[2] + sh * s.q[1];
    q3 = ch * s.q[3] + sh * s.q[0];
    s.q[0] = q0, s.q[1] = q1, s.q[2] = q2, s.q[3] = q3;
  }
}

void FusionAhrs::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  const Vec3* m = mag_or_null(mag_b);
  if (p_.inverse_sqrt == Params::InverseSqrt::approximate)
    step<true>(s_, c_, !mag_, gyr_b, acc_b, m, dt);
  else
    step<false>(s_, c_, !mag_, gyr_b, acc_b, m, dt);
}

Quat FusionAhrs::q_eb() const { return enu_of(s_.q); }

// The loop with the state in locals (through the members it would be stored and reloaded every
// sample, on the dependency chain).
template <bool Approx>
[[gnu::always_inline]] inline void FusionAhrs::run_loop(const ImuSeries& series, bool mag, bool with_q, bool with_angle,
                                                        FilterOutput& out) {
  State s = s_;
  const Settings c = c_;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Vec3* m = mag && series.mag_b[k].squaredNorm() > 0.0 ? &series.mag_b[k] : nullptr;  // mag_or_null
    step<Approx>(s, c, !mag_, series.gyr_b[k], series.acc_b[k], m, series.dt(k));
    const Quat q = enu_of(s.q);
    if (with_q) out.q_eb.push_back(q);
    if (with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(q, conv_)));  // Filter3D::angle()
  }
  s_ = s;
}

// The loop built for each x86-64 level (core/isa_levels.hpp) and chosen once per process; scalar
// IEEE arithmetic with -ffp-contract=off, so every level gives the same bits.
struct FusionAhrsLoops {
  using Loop = void (*)(FusionAhrs&, const ImuSeries&, bool, bool, bool, FilterOutput&);
#define IMUBENCH_FUSION_AHRS_LOOP(NAME, ATTR, APPROX)                                                                   \
  ATTR static void NAME(FusionAhrs& f, const ImuSeries& s, bool mag, bool with_q, bool with_angle, FilterOutput& out) { \
    f.run_loop<APPROX>(s, mag, with_q, with_angle, out);                                                                \
  }
  IMUBENCH_FUSION_AHRS_LOOP(approx_baseline, , true)
  IMUBENCH_FUSION_AHRS_LOOP(exact_baseline, , false)
  IMUBENCH_FUSION_AHRS_LOOP(approx_x86_64_v3, IMUBENCH_TARGET_X86_64_V3, true)
  IMUBENCH_FUSION_AHRS_LOOP(exact_x86_64_v3, IMUBENCH_TARGET_X86_64_V3, false)
  IMUBENCH_FUSION_AHRS_LOOP(approx_x86_64_v4, IMUBENCH_TARGET_X86_64_V4, true)
  IMUBENCH_FUSION_AHRS_LOOP(exact_x86_64_v4, IMUBENCH_TARGET_X86_64_V4, false)
#undef IMUBENCH_FUSION_AHRS_LOOP
  static Loop pick(bool approx) {
    return approx ? pick_level<Loop>(approx_baseline, approx_x86_64_v3, approx_x86_64_v4)
                  : pick_level<Loop>(exact_baseline, exact_x86_64_v3, exact_x86_64_v4);
  }
};

FilterOutput FusionAhrs::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  FilterOutput out = begin_run(s, with_q, with_angle);
  static const FusionAhrsLoops::Loop approx = FusionAhrsLoops::pick(true), exact = FusionAhrsLoops::pick(false);
  (p_.inverse_sqrt == Params::InverseSqrt::approximate ? approx : exact)(*this, s, uses_mag() && s.has_mag, with_q, with_angle, out);
  return out;
}

FusionAhrs::Internals FusionAhrs::internals() const {
  auto error_deg = [](const Rejection& r) {
    return rad2deg(std::asin(std::min(1.0, 2.0 * std::sqrt(double(dot(r.half_feedback, r.half_feedback))))));
  };
  return {.ramped_gain = s_.ramped_gain,
          .startup = s_.startup,
          .angular_rate_recovery = s_.angular_rate_recovery,
          .acceleration_error_deg = error_deg(s_.acc),
          .accelerometer_ignored = s_.acc.ignored,
          .acceleration_recovery = s_.acc.trigger > s_.acc.timeout,
          .magnetic_error_deg = error_deg(s_.mag),
          .magnetometer_ignored = s_.mag.ignored,
          .magnetic_recovery = s_.mag.trigger > s_.mag.timeout};
}

}  // namespace imubench
