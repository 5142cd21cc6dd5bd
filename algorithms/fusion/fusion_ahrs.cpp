#include "algorithms/fusion/fusion_ahrs.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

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
      choice<Params>("inverse_sqrt", &Params::inverse_sqrt, {"approximate", "exact"},
                     "approximate: the library's fast inverse square root (default); exact: 1/sqrt")};
  return t;
}

FusionAhrs::FusionAhrs(const Params& p)
    : Filter3D(p),
      p_(p),
      approx_(p.inverse_sqrt == "approximate"),
      gain_(static_cast<float>(p.gain)),
      gyr_range_dps_(p.gyroscope_range == 0.0 ? FLT_MAX : 0.98f * static_cast<float>(p.gyroscope_range)),
      acc_threshold_(rejection_threshold(p.acceleration_rejection)),
      mag_threshold_(rejection_threshold(p.magnetic_rejection)) {}

float FusionAhrs::inv_sqrt(float x) const {
  if (!approx_) return 1.0f / std::sqrt(x);
  // Halve the exponent and negate it by integer arithmetic on the bits (the estimate), then one
  // Newton step with coefficients tuned for the smallest relative error (the library's constants).
  std::int32_t i;
  std::memcpy(&i, &x, sizeof i);
  i = 0x5F1F1412 - (i >> 1);
  float y;
  std::memcpy(&y, &i, sizeof y);
  return y * (1.69000231f - 0.714158168f * x * y * y);
}

void FusionAhrs::configure(double fs_hz) {
  recovery_period_ = fs_hz > 0.0 ? static_cast<int>(std::lround(p_.recovery_trigger_period * fs_hz)) : 0;
  if (p_.gain == 0.0 || recovery_period_ == 0) acc_threshold_ = mag_threshold_ = FLT_MAX;
  ts_ = fs_hz > 0.0 ? 1.0f / static_cast<float>(fs_hz) : 0.0f;
  ramp_step_ = (kStartupGain - gain_) / kStartupPeriod;
}

void FusionAhrs::restart() {
  startup_ = true;
  ramped_gain_ = kStartupGain;
  angular_rate_recovery_ = false;
  acc_ = Rejection{}, mag_r_ = Rejection{};
  acc_.timeout = mag_r_.timeout = recovery_period_;
}

void FusionAhrs::reset(double fs_hz, const Quat* initial) {
  configure(fs_hz);
  restart();
  const Quat q = initial ? enu_to_nwu(initial->normalized()) : Quat::Identity();
  q_[0] = float(q.w()), q_[1] = float(q.x()), q_[2] = float(q.y()), q_[3] = float(q.z());
}

bool FusionAhrs::accept(Rejection& r, const float e[3], float threshold) const {
  std::copy(e, e + 3, r.half_feedback);
  r.ignored = true;
  if (startup_ || dot(e, e) <= threshold) {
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
    r.timeout = recovery_period_;
  }
  r.trigger = std::clamp(r.trigger, 0, recovery_period_);
  return !r.ignored;
}

void FusionAhrs::step(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  const float g[3] = {float(rad2deg(gyr_b.x())), float(rad2deg(gyr_b.y())), float(rad2deg(gyr_b.z()))};
  const float a[3] = {float(acc_b.x() / kG), float(acc_b.y() / kG), float(acc_b.z() / kG)};
  const float ts = ts_ > 0.0f ? ts_ : float(dt);

  if (std::abs(g[0]) > gyr_range_dps_ || std::abs(g[1]) > gyr_range_dps_ || std::abs(g[2]) > gyr_range_dps_) {
    restart();
    angular_rate_recovery_ = true;
  }
  if (startup_) {
    ramped_gain_ -= ramp_step_ * ts;
    if (ramped_gain_ < gain_ || gain_ == 0.0f) {
      ramped_gain_ = gain_;
      startup_ = false;
      angular_rate_recovery_ = false;
    }
  }

  const float w = q_[0], x = q_[1], y = q_[2], z = q_[3];
  // ½ R(q)ᵀ e_z: the estimated direction of gravity (up) in body axes, half size.
  const float half_g[3] = {x * z - w * y, y * z + w * x, w * w - 0.5f + z * z};
  // The feedback c × r, normalised when c and r are more than 90° apart.
  auto feedback = [this](const float c[3], const float r[3], float out[3]) {
    cross(c, r, out);
    if (dot(c, r) < 0.0f) {
      const float s = inv_sqrt(dot(out, out));
      for (int i = 0; i < 3; ++i) out[i] *= s;
    }
  };
  float fb[3] = {0, 0, 0};
  acc_.ignored = true;
  if (!is_zero(a)) {
    const float s = inv_sqrt(dot(a, a));
    const float an[3] = {a[0] * s, a[1] * s, a[2] * s};
    float e[3];
    feedback(an, half_g, e);
    if (accept(acc_, e, acc_threshold_)) std::copy(e, e + 3, fb);
  }
  mag_r_.ignored = true;
  if (const Vec3* mb = mag_or_null(mag_b)) {
    const float m[3] = {float(mb->x()), float(mb->y()), float(mb->z())};
    // ½ R(q)ᵀ e_y: the estimated west in body axes, half size.
    const float half_w[3] = {x * y + w * z, w * w - 0.5f + y * y, y * z - w * x};
    float west[3];
    cross(half_g, m, west);
    const float s = inv_sqrt(dot(west, west));
    for (float& v : west) v *= s;
    float e[3];
    feedback(west, half_w, e);
    if (accept(mag_r_, e, mag_threshold_))
      for (int i = 0; i < 3; ++i) fb[i] += e[i];
  }

  // ½ ω (rad/s) plus the gain times the half feedback, integrated over one period.
  const float half_rad = 0.5f * (static_cast<float>(kPi) / 180.0f);
  float v[3];
  for (int i = 0; i < 3; ++i) v[i] = (g[i] * half_rad + fb[i] * ramped_gain_) * ts;
  float q0 = w + (-x * v[0] - y * v[1] - z * v[2]);
  float q1 = x + (w * v[0] + y * v[2] - z * v[1]);
  float q2 = y + (w * v[1] - x * v[2] + z * v[0]);
  float q3 = z + (w * v[2] + x * v[1] - y * v[0]);
  const float r = inv_sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  q_[0] = q0 * r, q_[1] = q1 * r, q_[2] = q2 * r, q_[3] = q3 * r;

  if (!mag_ && startup_) {
    // Without a magnetometer the heading is held at zero during start-up.
    const float yaw = std::atan2(q_[0] * q_[3] + q_[1] * q_[2], 0.5f - q_[2] * q_[2] - q_[3] * q_[3]);
    const float c = std::cos(0.5f * yaw), s = -std::sin(0.5f * yaw);
    // (c, 0, 0, s) ⊗ q
    q0 = c * q_[0] - s * q_[3], q1 = c * q_[1] - s * q_[2], q2 = c * q_[2] + s * q_[1], q3 = c * q_[3] + s * q_[0];
    q_[0] = q0, q_[1] = q1, q_[2] = q2, q_[3] = q3;
  }
}

void FusionAhrs::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  step(gyr_b, acc_b, mag_b, dt);
}

// Normalised in double: the approximate normalisation leaves |q| a few 1e-4 off 1 (the state keeps it).
Quat FusionAhrs::q_eb() const { return nwu_to_enu(Quat(q_[0], q_[1], q_[2], q_[3]).normalized()); }

FilterOutput FusionAhrs::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  FilterOutput out = begin_run(s, with_q, with_angle);
  const bool mag = uses_mag() && s.has_mag;
  for (std::size_t k = 0; k < s.size(); ++k) {
    step(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    if (with_q) out.q_eb.push_back(FusionAhrs::q_eb());
    if (with_angle) out.angle_rad.push_back(Filter3D::angle());
  }
  return out;
}

Diagnostics FusionAhrs::diagnostics() const {
  auto error_deg = [](const Rejection& r) {
    return rad2deg(std::asin(std::min(1.0, 2.0 * std::sqrt(double(dot(r.half_feedback, r.half_feedback))))));
  };
  return {{"ramped_gain", ramped_gain_},
          {"startup", startup_ ? 1.0 : 0.0},
          {"angular_rate_recovery", angular_rate_recovery_ ? 1.0 : 0.0},
          {"acceleration_error_deg", error_deg(acc_)},
          {"accelerometer_ignored", acc_.ignored ? 1.0 : 0.0},
          {"acceleration_recovery", acc_.trigger > acc_.timeout ? 1.0 : 0.0},
          {"magnetic_error_deg", error_deg(mag_r_)},
          {"magnetometer_ignored", mag_r_.ignored ? 1.0 : 0.0},
          {"magnetic_recovery", mag_r_.trigger > mag_r_.timeout ? 1.0 : 0.0}};
}

}  // namespace imubench
