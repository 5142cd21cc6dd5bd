#include "algorithms/fusion/vqf.hpp"

#include <algorithm>
#include <cmath>

namespace imubench {

// ---------------------------------------------------------------- low-pass

template <int N>
void VqfLowPass<N>::configure(double tau_s, double ts_s) {
  pass_ = !(tau_s > 0.0) || !(ts_s > 0.0);
  if (!pass_) {
    // Bilinear transform with prewarping of the analogue 2nd-order Butterworth.
    const double fc = std::sqrt(2.0) / (2.0 * kPi * tau_s);
    const double c = std::tan(kPi * fc * ts_s);
    const double d = c * c + std::sqrt(2.0) * c + 1.0;
    b0_ = c * c / d, b1_ = 2.0 * b0_, b2_ = b0_;
    a1_ = 2.0 * (c * c - 1.0) / d;
    a2_ = (1.0 - std::sqrt(2.0) * c + c * c) / d;
    n_init_ = std::max(1L, static_cast<long>(std::ceil(tau_s / ts_s - 1e-9)));
  }
  reset();
}

template <int N>
void VqfLowPass<N>::reset() {
  n_ = 0;
  z1_.fill(0.0), z2_.fill(0.0), sum_.fill(0.0);
}

template <int N>
void VqfLowPass<N>::step(const double* x, double* y) {
  if (pass_) {
    for (int i = 0; i < N; ++i) y[i] = x[i];
    return;
  }
  if (n_ < n_init_) {
    ++n_;
    const double inv = 1.0 / static_cast<double>(n_);
    for (int i = 0; i < N; ++i) {
      sum_[i] += x[i];
      y[i] = sum_[i] * inv;
    }
    if (n_ == n_init_) {
      // Steady state of the direct form II transposed for a constant input equal to the mean.
      for (int i = 0; i < N; ++i) {
        z2_[i] = (b2_ - a2_) * y[i];
        z1_[i] = (b1_ - a1_) * y[i] + z2_[i];
      }
    }
    return;
  }
  for (int i = 0; i < N; ++i) {
    const double xi = x[i];
    const double yi = b0_ * xi + z1_[i];
    z1_[i] = b1_ * xi - a1_ * yi + z2_[i];
    z2_[i] = b2_ * xi - a2_ * yi;
    y[i] = yi;
  }
}

template class VqfLowPass<2>;
template class VqfLowPass<3>;
template class VqfLowPass<9>;

// ---------------------------------------------------------------- filter

namespace {
double wrap_pi(double a) {
  if (a > kPi) a -= 2.0 * kPi;
  else if (a < -kPi) a += 2.0 * kPi;
  return a;
}
double clip(double v, double lim) { return std::clamp(v, -lim, lim); }
}  // namespace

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
                   "time for the bias sd to grow by 0.1 bias_sigma_init; default 100"),
      real<Params>("bias_clip", &Params::bias_clip, 0.0, 1e3, "deg/s", "bound on the bias estimate; default 2"),
      real<Params>("bias_sigma_motion", &Params::bias_sigma_motion, 1e-6, 100.0, "deg/s",
                   "steady-state bias sd in motion; default 0.1"),
      real<Params>("bias_vertical_forgetting_factor", &Params::bias_vertical_forgetting_factor, 0.0, 1.0, "",
                   "relative weight of the vertical bias observation in motion; default 1e-4"),
      real<Params>("bias_sigma_rest", &Params::bias_sigma_rest, 1e-6, 100.0, "deg/s",
                   "steady-state bias sd at rest; default 0.03"),
      real<Params>("rest_min_t", &Params::rest_min_t, 0.0, 1e4, "s", "quiet time before rest is declared; default 1.5"),
      real<Params>("rest_filter_tau", &Params::rest_filter_tau, 0.0, 1e4, "s", "rest detector low-pass tau; default 0.5"),
      real<Params>("rest_th_gyr", &Params::rest_th_gyr, 0.0, 1e4, "deg/s", "rest threshold on the gyro; default 2"),
      real<Params>("rest_th_acc", &Params::rest_th_acc, 0.0, 1e3, "m/s^2", "rest threshold on the acc; default 0.5"),
      real<Params>("mag_current_tau", &Params::mag_current_tau, 0.0, 1e4, "s", "field norm/dip low-pass tau; default 0.05"),
      real<Params>("mag_ref_tau", &Params::mag_ref_tau, 0.0, 1e5, "s", "reference norm/dip update tau; default 20"),
      real<Params>("mag_norm_th", &Params::mag_norm_th, 0.0, 10.0, "", "relative field-norm threshold; default 0.1"),
      real<Params>("mag_dip_th", &Params::mag_dip_th, 0.0, 180.0, "deg", "dip-angle threshold; default 10"),
      real<Params>("mag_new_time", &Params::mag_new_time, 0.0, 1e5, "s", "time to accept a new field; default 20"),
      real<Params>("mag_new_first_time", &Params::mag_new_first_time, 0.0, 1e5, "s",
                   "time to accept the first field; default 5"),
      real<Params>("mag_new_min_gyr", &Params::mag_new_min_gyr, 0.0, 1e4, "deg/s",
                   "minimum rate for the new-field timer; default 20"),
      real<Params>("mag_min_undisturbed_time", &Params::mag_min_undisturbed_time, 0.0, 1e5, "s",
                   "undisturbed time before trusting the field again; default 0.5"),
      real<Params>("mag_max_rejection_time", &Params::mag_max_rejection_time, 0.0, 1e6, "s",
                   "longest full rejection of a disturbed field; default 60"),
      real<Params>("mag_rejection_factor", &Params::mag_rejection_factor, 1.0, 1e6, "",
                   "gain divisor after the maximum rejection time; default 2")};
  return t;
}

Vqf::Vqf(const Params& p)
    : Filter3D(p),
      p_(p),
      bias_clip_(deg2rad(p.bias_clip)),
      rest_th_gyr2_(std::pow(deg2rad(p.rest_th_gyr), 2)),
      rest_th_acc2_(p.rest_th_acc * p.rest_th_acc),
      mag_dip_th_(deg2rad(p.mag_dip_th)),
      mag_new_min_gyr_(deg2rad(p.mag_new_min_gyr)) {}

void Vqf::configure(double ts) {
  ts_ = ts;
  inv_ts_ = 1.0 / ts;
  auto gain = [ts](double tau) { return tau > 0.0 ? 1.0 - std::exp(-ts / tau) : 1.0; };
  k_mag_ = gain(p_.tau_mag);
  k_mag_ref_ = gain(p_.mag_ref_tau);
  // Bias Kalman filter: the measurement noise w is chosen so that the steady-state posterior
  // variance under the per-sample process noise v is σ² (scalar Riccati: w = σ⁴/v + σ²).
  const double s0 = deg2rad(p_.bias_sigma_init);
  bias_p0_ = s0 * s0;
  bias_v_ = std::pow(0.1 * s0, 2) * ts / p_.bias_forgetting_time;
  const double pm = std::pow(deg2rad(p_.bias_sigma_motion), 2);
  w_motion_ = pm * pm / bias_v_ + pm;
  w_vertical_ = w_motion_ / std::max(p_.bias_vertical_forgetting_factor, 1e-10);
  const double pr = std::pow(deg2rad(p_.bias_sigma_rest), 2);
  w_rest_ = pr * pr / bias_v_ + pr;
  acc_lp_.configure(p_.tau_acc, ts);
  r_lp_.configure(p_.tau_acc, ts);
  rb_lp_.configure(p_.tau_acc, ts);
  rest_gyr_lp_.configure(p_.rest_filter_tau, ts);
  rest_acc_lp_.configure(p_.rest_filter_tau, ts);
  mag_nd_lp_.configure(p_.mag_current_tau, ts);
}

void Vqf::reset(double fs_hz, const Quat* initial) {
  // The three-quaternion state starts with the whole initial attitude in q_gyr: I is arbitrary, and
  // the running-mean start of the low-passes re-corrects inclination and heading from sample one.
  q_gyr_ = initial ? initial->normalized() : Quat::Identity();
  q_acc_ = Quat::Identity();
  out_ = q_gyr_;
  delta_ = 0.0;
  bias_.setZero();
  P_ = Mat3::Zero();
  rest_gyr_last_.setZero();
  rest_t_ = 0.0, rest_ = false;
  k_mag_init_ = 1.0;
  ref_norm_ = 0.0, ref_dip_ = 0.0, cand_norm_ = -1.0, cand_dip_ = 0.0;
  undist_t_ = 0.0, cand_t_ = 0.0, reject_t_ = 0.0;
  mag_dist_ = true;
  started_ = fs_hz > 0.0;
  if (started_) configure(1.0 / fs_hz);
  P_.diagonal().setConstant(bias_p0_);
}

void Vqf::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  if (!started_) {
    // No sampling rate was told: the coefficients follow the first sample interval.
    configure(dt > 0.0 ? dt : 0.01);
    P_.diagonal().setConstant(bias_p0_);
    started_ = true;
  }
  update_gyr(gyr_b, dt);
  update_acc(acc_b);
  const Vec3* m = mag_or_null(mag_b);
  if (m) update_mag(*m);
  const Quat q6 = quat6d();
  Quat q = q6;
  if (mag_) {
    const double h = 0.5 * delta_;
    q = Quat(std::cos(h), 0.0, 0.0, std::sin(h)) * q6;
  }
  out_ = sign_aligned(q.normalized(), out_);
}

void Vqf::update_gyr(const Vec3& g, double dt) {
  Vec3 lp;
  rest_gyr_lp_.step(g.data(), lp.data());
  rest_gyr_last_ = lp;
  // A bias larger than the clip cannot be at rest, whatever the deviation says.
  if ((g - lp).squaredNorm() >= rest_th_gyr2_ || lp.squaredNorm() > bias_clip_ * bias_clip_) {
    rest_t_ = 0.0;
    rest_ = false;
  }
  const Vec3 w = g - bias_;
  const double wn = w.norm();
  if (wn > 1e-12) {
    const double h = 0.5 * wn * dt;
    double c, s;
    if (h < 0.05) {
      // Taylor series of cos h and sin(h)/|ω| (error below 1e-14 at h < 0.05): a per-sample
      // rotation is small at IMU rates and this avoids sincos.
      const double h2 = h * h;
      c = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 / 720.0));
      s = 0.5 * dt * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 / 5040.0)));
    } else {
      c = std::cos(h), s = std::sin(h) / wn;
    }
    q_gyr_ = q_gyr_ * Quat(c, s * w.x(), s * w.y(), s * w.z());
    q_gyr_.normalize();
  }
}

void Vqf::update_acc(const Vec3& a) {
  if (a.squaredNorm() == 0.0) return;
  Vec3 alp;
  rest_acc_lp_.step(a.data(), alp.data());
  if ((a - alp).squaredNorm() >= rest_th_acc2_) {
    rest_t_ = 0.0;
    rest_ = false;
  } else {
    rest_t_ += ts_;
    if (rest_t_ >= p_.rest_min_t) rest_ = true;
  }

  // Inclination: low-pass the specific force in I, take it into E' and rotate it onto +z.
  Vec3 a_i = q_gyr_ * a;
  acc_lp_.step(a_i.data(), a_i.data());
  const Vec3 a_e = (q_acc_ * a_i).normalized();
  const double w = std::sqrt(std::max(0.0, (a_e.z() + 1.0) * 0.5));
  const Quat qc = w > 1e-6 ? Quat(w, 0.5 * a_e.y() / w, -0.5 * a_e.x() / w, 0.0) : Quat(0.0, 1.0, 0.0, 0.0);
  q_acc_ = (qc * q_acc_).normalized();

  if (!p_.motion_bias && !p_.rest_bias) return;
  Mat3 rlp = Mat3::Identity();
  double rb[2] = {0.0, 0.0};
  if (p_.motion_bias) {
    // The correction reflects the low-passed drift, so the model uses the low-passed R and R b̂.
    Mat3 r = quat6d().toRotationMatrix();
    rb[0] = r.row(0).dot(bias_), rb[1] = r.row(1).dot(bias_);
    r_lp_.step(r.data(), r.data());
    rb_lp_.step(rb, rb);
    rlp = r;
  }
  // Process noise also without a measurement, bounded by the initial uncertainty.
  if (P_(0, 0) < bias_p0_) P_.diagonal().array() += bias_v_;

  // Measurement y = H b with diagonal noise W: processed as three scalar updates, which is the
  // batch Kalman update without the 3x3 inverse.
  Vec3 y;
  Mat3 h;
  Vec3 wdiag;
  if (rest_ && p_.rest_bias) {
    y = rest_gyr_last_;
    h = Mat3::Identity();
    wdiag.setConstant(w_rest_);
  } else if (p_.motion_bias) {
    // Correction as an angular rate in E': the estimated drift is its negative (horizontal only).
    y = Vec3(-a_e.y() * inv_ts_ + rb[0], a_e.x() * inv_ts_ + rb[1], 0.0);
    h = rlp;
    wdiag = Vec3(w_motion_, w_motion_, w_vertical_);
  } else {
    return;
  }
  for (int i = 0; i < 3; ++i) {
    const Vec3 hi = h.row(i).transpose();
    const double e = clip(y[i] - hi.dot(bias_), bias_clip_);
    const Vec3 ph = P_ * hi;
    const Vec3 k = ph / (hi.dot(ph) + wdiag[i]);
    bias_ += k * e;
    P_.noalias() -= k * ph.transpose();
  }
  for (int i = 0; i < 3; ++i) bias_[i] = clip(bias_[i], bias_clip_);
}

void Vqf::update_mag(const Vec3& m) {
  const Vec3 m_e = quat6d() * m;
  if (p_.mag_rejection) {
    const double n = m_e.norm();
    double nd[2] = {n, -std::asin(std::clamp(m_e.z() / n, -1.0, 1.0))};
    mag_nd_lp_.step(nd, nd);
    const double th = p_.mag_norm_th;
    if (std::abs(nd[0] - ref_norm_) < th * ref_norm_ && std::abs(nd[1] - ref_dip_) < mag_dip_th_) {
      undist_t_ += ts_;
      if (undist_t_ >= p_.mag_min_undisturbed_time) {
        mag_dist_ = false;
        ref_norm_ += k_mag_ref_ * (nd[0] - ref_norm_);
        ref_dip_ += k_mag_ref_ * (nd[1] - ref_dip_);
      }
    } else {
      undist_t_ = 0.0;
      mag_dist_ = true;
    }
    // A new homogeneous field is accepted only after being consistent while the sensor rotates
    // (at rest a local disturbance would look consistent too).
    if (std::abs(nd[0] - cand_norm_) < th * cand_norm_ && std::abs(nd[1] - cand_dip_) < mag_dip_th_) {
      if (rest_gyr_last_.squaredNorm() >= mag_new_min_gyr_ * mag_new_min_gyr_) cand_t_ += ts_;
      cand_norm_ += k_mag_ref_ * (nd[0] - cand_norm_);
      cand_dip_ += k_mag_ref_ * (nd[1] - cand_dip_);
      if (mag_dist_ && (cand_t_ >= p_.mag_new_time || (ref_norm_ == 0.0 && cand_t_ >= p_.mag_new_first_time))) {
        ref_norm_ = cand_norm_, ref_dip_ = cand_dip_;
        mag_dist_ = false;
        undist_t_ = p_.mag_min_undisturbed_time;
      }
    } else {
      cand_t_ = 0.0;
      cand_norm_ = nd[0], cand_dip_ = nd[1];
    }
  }

  const double err = wrap_pi(std::atan2(m_e.x(), m_e.y()) - delta_);
  double k = k_mag_;
  if (p_.mag_rejection) {
    if (mag_dist_) {
      if (reject_t_ <= p_.mag_max_rejection_time) {
        reject_t_ += ts_;
        k = 0.0;
      } else {
        k /= p_.mag_rejection_factor;
      }
    } else {
      reject_t_ = std::max(reject_t_ - p_.mag_rejection_factor * ts_, 0.0);
    }
  }
  // Start-up: gain at least 1/n on the n-th update, so δ begins as the running mean of the headings.
  if (k_mag_init_ > 0.0) {
    k = std::max(k, k_mag_init_);
    k_mag_init_ = k_mag_init_ / (k_mag_init_ + 1.0);
    if (k_mag_init_ < k_mag_) k_mag_init_ = 0.0;
  }
  delta_ = wrap_pi(delta_ + k * err);
}

double Vqf::bias_sigma() const { return std::sqrt(std::max(0.0, P_.diagonal().maxCoeff())); }

Diagnostics Vqf::diagnostics() const {
  return {{"bias_x_dps", rad2deg(bias_.x())}, {"bias_y_dps", rad2deg(bias_.y())},
          {"bias_z_dps", rad2deg(bias_.z())}, {"bias_sigma_dps", rad2deg(bias_sigma())},
          {"rest", rest_ ? 1.0 : 0.0},        {"mag_disturbed", mag_dist_ ? 1.0 : 0.0},
          {"heading_offset_deg", rad2deg(delta_)}};
}

}  // namespace imubench
