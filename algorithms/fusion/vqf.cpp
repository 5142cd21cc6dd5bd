#include "algorithms/fusion/vqf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "algorithms/core/isa_levels.hpp"

namespace imubench {

// ---------------------------------------------------------------- low-pass

VqfLowPassCoeffs VqfLowPassCoeffs::make(double tau_s, double ts_s) {
  VqfLowPassCoeffs c;
  c.tau_s = tau_s, c.ts_s = ts_s;
  c.pass = !(tau_s > 0.0) || !(ts_s > 0.0);
  if (c.pass) return c;
  // Analogue 2nd-order Butterworth, bilinear transform with prewarping at f_c.
  const double fc = std::sqrt(2.0) / (2.0 * kPi) / tau_s;
  const double k = std::tan(kPi * fc * ts_s);
  const double d = k * k + std::sqrt(2.0) * k + 1.0;
  c.b[0] = k * k / d, c.b[1] = 2.0 * c.b[0], c.b[2] = c.b[0];
  c.a[0] = 2.0 * (k * k - 1.0) / d;
  c.a[1] = (1.0 - std::sqrt(2.0) * k + k * k) / d;
  return c;
}

// ---------------------------------------------------------------- coefficients and state

namespace {
double wrap_pi(double a) {
  if (a > kPi) a -= 2.0 * kPi;
  else if (a < -kPi) a += 2.0 * kPi;
  return a;
}
double gain_from_tau(double tau, double ts) {
  if (tau < 0.0) return 0.0;  // the library's convention: a negative τ disables the update
  if (tau == 0.0) return 1.0;
  return 1.0 - std::exp(-ts / tau);
}
[[gnu::always_inline]] inline Vec3 clipped(Vec3 v, double lim) { return v.cwiseMax(-lim).cwiseMin(lim); }
}  // namespace

VqfCoefficients VqfCoefficients::make(const VqfParams& p, double ts) {
  VqfCoefficients c;
  c.ts = ts;
  c.acc_lp = VqfLowPassCoeffs::make(p.tau_acc, ts);
  c.k_mag = gain_from_tau(p.tau_mag, ts);
  const double s0 = deg2rad(p.bias_sigma_init);
  c.bias_p0 = s0 * s0;
  // The process noise raises the variance from 0 to (0.1 °/s)² in bias_forgetting_time (authors);
  // the early_rejection form raised it to (0.1·bias_sigma_init)² instead.
  const double v_sd = p.form == VqfParams::Form::early_rejection ? 0.1 * s0 : deg2rad(0.1);
  c.bias_v = v_sd * v_sd * ts / p.bias_forgetting_time;
  const double pm = std::pow(deg2rad(p.bias_sigma_motion), 2);
  c.bias_motion_w = pm * pm / c.bias_v + pm;
  c.bias_vertical_w = c.bias_motion_w / std::max(p.bias_vertical_forgetting_factor, 1e-10);
  const double pr = std::pow(deg2rad(p.bias_sigma_rest), 2);
  c.bias_rest_w = pr * pr / c.bias_v + pr;
  c.rest_gyr_lp = VqfLowPassCoeffs::make(p.rest_filter_tau, ts);
  c.rest_acc_lp = VqfLowPassCoeffs::make(p.rest_filter_tau, ts);
  c.k_mag_ref = gain_from_tau(p.mag_ref_tau, ts);
  c.mag_norm_dip_lp = VqfLowPassCoeffs::make(p.mag_current_tau, ts);
  c.bias_clip = deg2rad(p.bias_clip);
  c.rest_th_gyr = deg2rad(p.rest_th_gyr);
  c.rest_th_acc = p.rest_th_acc;
  c.mag_dip_th = deg2rad(p.mag_dip_th);
  c.mag_new_min_gyr = deg2rad(p.mag_new_min_gyr);
  c.mag_reject_t0 = p.form == VqfParams::Form::early_rejection ? 0.0 : p.mag_max_rejection_time;
  return c;
}

VqfState VqfState::initial(const VqfCoefficients& c) {
  VqfState s;
  s.bias_p = Mat3::Identity() * c.bias_p0;
  s.mag_reject_t = c.mag_reject_t0;
  return s;
}

// ---------------------------------------------------------------- filter

Descriptor Vqf::describe() {
  Descriptor d;
  d.bench_batch = true;
  d.bench.push_back({"", {}, "broad"});  // the authors' defaults, against their C++
  return d;
}

const ParamTable<Vqf::Params>& Vqf::param_table() {
  static const ParamTable<Params> t{
      IMUBENCH_3D_COMMON_FIELDS(Params),
      real<Params>("tau_acc", &Params::tau_acc, 0.0, 1e4, "s", "accelerometer low-pass time constant; default 3 (paper)"),
      real<Params>("tau_mag", &Params::tau_mag, 0.0, 1e4, "s", "heading correction time constant; default 9 (paper)"),
      boolean<Params>("motion_bias", &Params::motion_bias, "gyro bias estimation in motion; default on"),
      boolean<Params>("rest_bias", &Params::rest_bias, "gyro bias estimation at rest; default on"),
      boolean<Params>("mag_rejection", &Params::mag_rejection, "magnetic disturbance rejection; default on"),
      real<Params>("bias_sigma_init", &Params::bias_sigma_init, 1e-6, 100.0, "deg/s", "initial bias sd; default 0.5"),
      real<Params>("bias_forgetting_time", &Params::bias_forgetting_time, 1e-3, 1e7, "s",
                   "time for the bias variance to grow by (0.1 deg/s)^2; default 100"),
      real<Params>("bias_clip", &Params::bias_clip, 0.0, 1e3, "deg/s", "bound on the bias estimate; default 2"),
      real<Params>("bias_sigma_motion", &Params::bias_sigma_motion, 1e-6, 100.0, "deg/s", "steady-state bias sd in motion; default 0.1"),
      real<Params>("bias_vertical_forgetting_factor", &Params::bias_vertical_forgetting_factor, 0.0, 1.0, "",
                   "relative weight of the vertical bias observation in motion; default 1e-4"),
      real<Params>("bias_sigma_rest", &Params::bias_sigma_rest, 1e-6, 100.0, "deg/s", "steady-state bias sd at rest; default 0.03"),
      real<Params>("rest_min_t", &Params::rest_min_t, 0.0, 1e4, "s", "quiet time before rest is declared; default 1.5"),
      real<Params>("rest_filter_tau", &Params::rest_filter_tau, 0.0, 1e4, "s", "rest detector low-pass tau; default 0.5"),
      real<Params>("rest_th_gyr", &Params::rest_th_gyr, 0.0, 1e4, "deg/s", "rest threshold on the gyro; default 2"),
      real<Params>("rest_th_acc", &Params::rest_th_acc, 0.0, 1e3, "m/s^2", "rest threshold on the acc; default 0.5"),
      real<Params>("mag_current_tau", &Params::mag_current_tau, 0.0, 1e4, "s", "field norm/dip low-pass tau; default 0.05"),
      real<Params>("mag_ref_tau", &Params::mag_ref_tau, 0.0, 1e5, "s", "reference norm/dip update tau; default 20"),
      real<Params>("mag_norm_th", &Params::mag_norm_th, 0.0, 10.0, "", "relative field-norm threshold; default 0.1"),
      real<Params>("mag_dip_th", &Params::mag_dip_th, 0.0, 180.0, "deg", "dip-angle threshold; default 10"),
      real<Params>("mag_new_time", &Params::mag_new_time, 0.0, 1e5, "s", "time to accept a new field; default 20"),
      real<Params>("mag_new_first_time", &Params::mag_new_first_time, 0.0, 1e5, "s", "time to accept the first field; default 5"),
      real<Params>("mag_new_min_gyr", &Params::mag_new_min_gyr, 0.0, 1e4, "deg/s", "minimum rate for the new-field timer; default 20"),
      real<Params>("mag_min_undisturbed_time", &Params::mag_min_undisturbed_time, 0.0, 1e5, "s",
                   "undisturbed time before trusting the field again; default 0.5"),
      real<Params>("mag_max_rejection_time", &Params::mag_max_rejection_time, 0.0, 1e6, "s",
                   "longest full rejection of a disturbed field; default 60"),
      real<Params>("mag_rejection_factor", &Params::mag_rejection_factor, 1.0, 1e6, "",
                   "gain divisor after the maximum rejection time; default 2"),
      choice<Params>("form", &Params::form, {{"authors", Params::Form::authors}, {"early_rejection", Params::Form::early_rejection}},
                     "authors: the authors' library; early_rejection: rejection timer from 0 and 4x smaller bias "
                     "process noise (docs/orientation-references.md)")};
  return t;
}

Vqf::Vqf(const Params& p) : Filter3D(p), p_(p) {}

void Vqf::configure(double ts) {
  c_ = VqfCoefficients::make(p_, ts);
  configured_ = true;
}

void Vqf::reset_state() { state_ = VqfState::initial(c_); }

void Vqf::set_state(const VqfState& s) {
  state_ = s;
  out_ = mag_ ? quat_9d() : quat_6d();
}

void Vqf::reset(double fs_hz, const Quat* initial) {
  configured_ = false;
  if (fs_hz > 0.0) configure(1.0 / fs_hz);
  reset_state();
  // The library starts at the identity; a given attitude goes into q_gyr (I is arbitrary, and
  // the running-mean start of the low-passes re-corrects inclination and heading from sample one).
  if (initial) state_.gyr_quat = initial->normalized();
  out_ = state_.gyr_quat;
}

[[gnu::always_inline]] inline void Vqf::gyr_step(const Vec3& gyr) {
  VqfState& s = state_;
  if (p_.rest_bias || p_.mag_rejection) {
    s.rest_gyr_lp.step(c_.rest_gyr_lp, gyr.data(), s.rest_last_gyr_lp.data());
    const Vec3& lp = s.rest_last_gyr_lp;
    // A low-passed rate beyond the bias clip cannot be a bias at rest, whatever the deviation says.
    if ((gyr - lp).squaredNorm() >= c_.rest_th_gyr * c_.rest_th_gyr || lp.cwiseAbs().maxCoeff() > c_.bias_clip) {
      s.rest_t = 0.0;
      s.rest_detected = false;
    }
  }
  const Vec3 w = gyr - s.bias;
  const double wn = w.norm();
  if (wn > std::numeric_limits<double>::epsilon()) {
    const double h = 0.5 * wn * c_.ts;
    double cs, sn;
    if (h < 0.05) {
      // The Taylor series of cos h and sin(h)/|ω| (truncation below 1e-15 at h < 0.05, i.e. below
      // 5.7 deg per sample): a step is small at IMU rates, and this avoids a sincos call.
      const double h2 = h * h;
      cs = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 / 720.0));
      sn = 0.5 * c_.ts * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 / 5040.0)));
    } else {
      cs = std::cos(h), sn = std::sin(h) / wn;
    }
    s.gyr_quat = s.gyr_quat * Quat(cs, sn * w.x(), sn * w.y(), sn * w.z());
    s.gyr_quat.normalize();
  }
}

[[gnu::always_inline]] inline void Vqf::acc_step(const Vec3& acc) {
  if (acc.x() == 0.0 && acc.y() == 0.0 && acc.z() == 0.0) return;
  VqfState& s = state_;
  if (p_.rest_bias) {
    s.rest_acc_lp.step(c_.rest_acc_lp, acc.data(), s.rest_last_acc_lp.data());
    if ((acc - s.rest_last_acc_lp).squaredNorm() >= c_.rest_th_acc * c_.rest_th_acc) {
      s.rest_t = 0.0;
      s.rest_detected = false;
    } else {
      s.rest_t += c_.ts;
      if (s.rest_t >= p_.rest_min_t) s.rest_detected = true;
    }
  }

  // Inclination: low-pass the specific force in I, take it into E' and rotate it onto +z.
  const Vec3 a_i = s.gyr_quat * acc;
  s.acc_lp.step(c_.acc_lp, a_i.data(), s.last_acc_lp.data());
  Vec3 a_e = s.acc_quat * s.last_acc_lp;
  const double an = a_e.norm();
  if (an >= std::numeric_limits<double>::epsilon()) a_e /= an;
  const double qw = std::sqrt((a_e.z() + 1.0) / 2.0);
  // Near a = (0, 0, −1) the correction is (within 1e-4 deg of) a half turn about x.
  const Quat corr = qw > 1e-6 ? Quat(qw, 0.5 * a_e.y() / qw, -0.5 * a_e.x() / qw, 0.0) : Quat(0.0, 1.0, 0.0, 0.0);
  s.acc_quat = corr * s.acc_quat;
  s.acc_quat.normalize();

  if (!p_.motion_bias && !p_.rest_bias) return;
  // The correction reflects the low-passed drift, so the motion model uses the low-passed R and R b̂.
  Mat3 r = quat_6d().toRotationMatrix();
  double rb[2] = {r.row(0).dot(s.bias), r.row(1).dot(s.bias)};
  s.motion_r_lp.step(c_.acc_lp, r.data(), r.data());
  s.motion_bias_lp.step(c_.acc_lp, rb, rb);

  Vec3 e, w;
  bool measure = true;
  if (s.rest_detected && p_.rest_bias) {
    e = s.rest_last_gyr_lp - s.bias;
    r.setIdentity();
    w.setConstant(c_.bias_rest_w);
  } else if (p_.motion_bias) {
    // The correction as an angular rate in E': the drift estimate is its negative (horizontal only).
    const Vec3 rb_now = r * s.bias;
    e = Vec3(-a_e.y() / c_.ts + rb[0] - rb_now.x(), a_e.x() / c_.ts + rb[1] - rb_now.y(), -rb_now.z());
    w = Vec3(c_.bias_motion_w, c_.bias_motion_w, c_.bias_vertical_w);
  } else {
    measure = false;
  }
  // Process noise also without a measurement, each variance bounded by the initial one.
  for (int i = 0; i < 3; ++i)
    if (s.bias_p(i, i) < c_.bias_p0) s.bias_p(i, i) += c_.bias_v;
  if (!measure) return;
  // The disagreement is clipped (this also bounds the harm of the first inclination correction).
  e = clipped(e, c_.bias_clip);
  // The library's update b += K e, P -= K R P with K = P Rᵀ (W + R P Rᵀ)⁻¹ for the diagonal W, as
  // three scalar updates (the same filter without the 3 × 3 inverse): row i of R with the residual
  // e_i less what the earlier rows have already moved b along it.
  const Vec3 b0 = s.bias;
  for (int i = 0; i < 3; ++i) {
    const Vec3 h = r.row(i).transpose();
    const Vec3 ph = s.bias_p * h;
    const Vec3 k = ph * (1.0 / (h.dot(ph) + w[i]));
    s.bias += k * (e[i] - h.dot(s.bias - b0));
    s.bias_p -= k * ph.transpose();
  }
  s.bias = clipped(s.bias, c_.bias_clip);
}

[[gnu::always_inline]] inline void Vqf::mag_step(const Vec3& mag, const Quat& q6, const Vec3& rest_gyr_lp) {
  if (mag.x() == 0.0 && mag.y() == 0.0 && mag.z() == 0.0) return;
  VqfState& s = state_;
  const Vec3 m_e = q6 * mag;
  if (p_.mag_rejection) {
    double nd[2] = {m_e.norm(), 0.0};
    nd[1] = -std::asin(m_e.z() / nd[0]);
    if (p_.mag_current_tau > 0.0) s.mag_norm_dip_lp.step(c_.mag_norm_dip_lp, nd, nd);
    const double th = p_.mag_norm_th;
    if (std::abs(nd[0] - s.mag_ref_norm) < th * s.mag_ref_norm && std::abs(nd[1] - s.mag_ref_dip) < c_.mag_dip_th) {
      s.mag_undisturbed_t += c_.ts;
      if (s.mag_undisturbed_t >= p_.mag_min_undisturbed_time) {
        s.mag_dist_detected = false;
        s.mag_ref_norm += c_.k_mag_ref * (nd[0] - s.mag_ref_norm);
        s.mag_ref_dip += c_.k_mag_ref * (nd[1] - s.mag_ref_dip);
      }
    } else {
      s.mag_undisturbed_t = 0.0;
      s.mag_dist_detected = true;
    }
    // A new homogeneous field is accepted only after being consistent while the sensor rotates
    // (at rest a local disturbance would look consistent too).
    if (std::abs(nd[0] - s.mag_candidate_norm) < th * s.mag_candidate_norm && std::abs(nd[1] - s.mag_candidate_dip) < c_.mag_dip_th) {
      if (rest_gyr_lp.norm() >= c_.mag_new_min_gyr) s.mag_candidate_t += c_.ts;
      s.mag_candidate_norm += c_.k_mag_ref * (nd[0] - s.mag_candidate_norm);
      s.mag_candidate_dip += c_.k_mag_ref * (nd[1] - s.mag_candidate_dip);
      if (s.mag_dist_detected &&
          (s.mag_candidate_t >= p_.mag_new_time || (s.mag_ref_norm == 0.0 && s.mag_candidate_t >= p_.mag_new_first_time))) {
        s.mag_ref_norm = s.mag_candidate_norm, s.mag_ref_dip = s.mag_candidate_dip;
        s.mag_dist_detected = false;
        s.mag_undisturbed_t = p_.mag_min_undisturbed_time;
      }
    } else {
      s.mag_candidate_t = 0.0;
      s.mag_candidate_norm = nd[0], s.mag_candidate_dip = nd[1];
    }
  }

  const double err = wrap_pi(std::atan2(m_e.x(), m_e.y()) - s.delta);
  double k = c_.k_mag;
  if (p_.mag_rejection) {
    if (s.mag_dist_detected) {
      if (s.mag_reject_t <= p_.mag_max_rejection_time) {
        s.mag_reject_t += c_.ts;
        k = 0.0;
      } else {
        k /= p_.mag_rejection_factor;
      }
    } else {
      s.mag_reject_t = std::max(s.mag_reject_t - p_.mag_rejection_factor * c_.ts, 0.0);
    }
  }
  // Start-up: gain at least 1/n on the n-th update while t < τ_mag, so δ begins as the running
  // mean of the headings.
  if (s.k_mag_init != 0.0) {
    k = std::max(k, s.k_mag_init);
    s.k_mag_init = s.k_mag_init / (s.k_mag_init + 1.0);
    if (s.k_mag_init * p_.tau_mag < c_.ts) s.k_mag_init = 0.0;
  }
  s.delta = wrap_pi(s.delta + k * err);
}

// A product of unit quaternions (unit to rounding, not renormalised, as the library).
[[gnu::always_inline]] inline Quat Vqf::output(const Quat& q6) const { return sign_aligned(mag_ ? with_heading(q6) : q6, out_); }

[[gnu::always_inline]] inline void Vqf::configure_from(double dt) {
  configure(dt > 0.0 ? dt : 0.01);
  const Quat q0 = state_.gyr_quat;
  reset_state();
  state_.gyr_quat = q0;
}

[[gnu::always_inline]] inline void Vqf::step(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  if (!configured_) configure_from(dt);
  gyr_step(gyr_b);
  acc_step(acc_b);
  // q_acc ⊗ q_gyr once for the heading and the output (the acc step has its own, before the bias).
  const Quat q6 = quat_6d();
  if (const Vec3* m = mag_or_null(mag_b)) mag_step(*m, q6, state_.rest_last_gyr_lp);
  out_ = output(q6);
}

void Vqf::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) { step(gyr_b, acc_b, mag_b, dt); }
void Vqf::update_gyr(const Vec3& gyr_b) { gyr_step(gyr_b); }
void Vqf::update_acc(const Vec3& acc_b) { acc_step(acc_b); }
void Vqf::update_mag(const Vec3& mag_b) { mag_step(mag_b, quat_6d(), state_.rest_last_gyr_lp); }

[[gnu::always_inline]] inline void Vqf::run_loop(const ImuSeries& s, bool with_q, bool with_angle, FilterOutput& out) {
  const bool mag = uses_mag() && s.has_mag;
  for (std::size_t k = 0; k < s.size(); ++k) {
    step(s.gyr_b[k], s.acc_b[k], mag ? &s.mag_b[k] : nullptr, s.dt(k));
    if (with_q) out.q_eb.push_back(out_);
    if (with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(out_, conv_)));  // Filter3D::angle()
  }
}

// The loop built for each x86-64 level (core/isa_levels.hpp) and chosen once per process; scalar
// IEEE arithmetic with -ffp-contract=off, so every level gives the bits of update().
struct VqfLoops {
  using Loop = void (*)(Vqf&, const ImuSeries&, bool, bool, FilterOutput&);
#define IMUBENCH_VQF_LOOP(NAME, ATTR)                                                                  \
  ATTR static void NAME(Vqf& f, const ImuSeries& s, bool with_q, bool with_angle, FilterOutput& out) { \
    f.run_loop(s, with_q, with_angle, out);                                                            \
  }
  IMUBENCH_VQF_LOOP(baseline, )
  IMUBENCH_VQF_LOOP(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
  IMUBENCH_VQF_LOOP(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#undef IMUBENCH_VQF_LOOP
};

FilterOutput Vqf::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  const std::shared_ptr<const VqfInclinationPass> pass = std::move(preset_pass_);
  preset_pass_.reset();
  FilterOutput out = begin_run(s, with_q, with_angle);
  if (pass && mag_ && s.has_mag && pass->q6.size() == s.size()) {
    heading_loop(s, *pass, with_q, with_angle, out);
    return out;
  }
  static const VqfLoops::Loop loop = pick_level<VqfLoops::Loop>(VqfLoops::baseline, VqfLoops::x86_64_v3, VqfLoops::x86_64_v4);
  loop(*this, s, with_q, with_angle, out);
  return out;
}

// ------------------------------------------------------- the shared inclination pass

namespace {

// The parameters that only the heading step (mag_step) and its coefficients read.
bool heading_only(const std::string& name) { return name == "tau_mag" || name.rfind("mag_", 0) == 0; }

// The heading fields of VqfState (what mag_step writes).
void copy_heading(const VqfState& from, VqfState& to) {
  to.delta = from.delta;
  to.k_mag_init = from.k_mag_init;
  to.mag_dist_detected = from.mag_dist_detected;
  to.mag_ref_norm = from.mag_ref_norm, to.mag_ref_dip = from.mag_ref_dip;
  to.mag_undisturbed_t = from.mag_undisturbed_t;
  to.mag_reject_t = from.mag_reject_t;
  to.mag_candidate_norm = from.mag_candidate_norm, to.mag_candidate_dip = from.mag_candidate_dip;
  to.mag_candidate_t = from.mag_candidate_t;
  to.mag_norm_dip_lp = from.mag_norm_dip_lp;
}

}  // namespace

std::vector<SharedInput> Vqf::shared_inputs() {
  if (!mag_) return {};
  std::string key = "vqf|inclination";
  for (const auto& [name, value] : param_table().values(p_))
    if (!heading_only(name)) key += "|" + name + "=" + param_value_str(value);
  return {{key,
           [p = p_](const ImuSeries& s) -> std::shared_ptr<const void> {
             return std::make_shared<const VqfInclinationPass>(Vqf(p).inclination_pass(s));
           },
           [this](std::shared_ptr<const void> in) { preset_pass_ = std::static_pointer_cast<const VqfInclinationPass>(std::move(in)); }}};
}

VqfInclinationPass Vqf::inclination_pass(const ImuSeries& s) {
  begin_run(s, false, false);
  VqfInclinationPass pass;
  pass.q6.reserve(s.size());
  pass.rest_gyr_lp.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {  // step() without its heading step and output
    if (!configured_) configure_from(s.dt(k));
    gyr_step(s.gyr_b[k]);
    acc_step(s.acc_b[k]);
    pass.q6.push_back(quat_6d());
    pass.rest_gyr_lp.push_back(state_.rest_last_gyr_lp);
  }
  pass.last = state_;
  return pass;
}

void Vqf::heading_loop(const ImuSeries& s, const VqfInclinationPass& pass, bool with_q, bool with_angle, FilterOutput& out) {
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!configured_) configure_from(s.dt(k));
    if (const Vec3* m = mag_or_null(&s.mag_b[k])) mag_step(*m, pass.q6[k], pass.rest_gyr_lp[k]);
    out_ = output(pass.q6[k]);
    if (with_q) out.q_eb.push_back(out_);
    if (with_angle) out.angle_rad.push_back(deg2rad(limb_angle_of_quat_deg(out_, conv_)));
  }
  VqfState heading = state_;
  state_ = pass.last;
  copy_heading(heading, state_);
}

double Vqf::bias_sigma() const {
  const Mat3& p = state_.bias_p;
  const double row_max = p.cwiseAbs().rowwise().sum().maxCoeff();
  return std::sqrt(std::min(row_max, c_.bias_p0));
}

}  // namespace imubench
