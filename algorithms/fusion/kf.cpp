#include "algorithms/fusion/kf.hpp"

namespace imubench {

KfNoise kf_noise(const KfCommonParams& p, double alpha, double beta, const LimbVariances& v) {
  if (p.form == "absolute") return {p.var_angle, p.var_bias, p.sz};
  return {beta * v.var_w, beta * v.var_z, alpha * v.var_z};
}

const ParamTable<Kf::Params>& Kf::param_table() {
  static const ParamTable<Params> t{IMUBENCH_KF_COMMON_FIELDS(Params)};
  return t;
}

Kf::Kf(const Params& p) : LimbFilter(parse_limb_convention(p.convention)), common_(p) {
  var_.configure(p.variance == "causal", p.causal_s);
}

void Kf::prepare(const ImuSeries& s) { var_.set_record(limb_record_variances(s, conv_)); }

void Kf::reset(double /*fs_hz*/, const Quat* initial) {
  var_.reset();
  started_ = false;
  have_initial_ = initial != nullptr;
  if (have_initial_) initial_deg_ = limb_angle_of_quat_deg(*initial, conv_);
  angle_deg_ = 0.0;
}

void Kf::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  step(gyr_b, measure(acc_b, mag_b), dt, common_.alpha, common_.beta);
}

void Kf::step(const Vec3& gyr_b, double z, double dt, double alpha, double beta) {
  const double w = limb_rate_dps(gyr_b, conv_);
  const LimbVariances v = var_.update(z, w, dt);
  if (!started_) {
    kf_.init(have_initial_ ? initial_deg_ : (common_.init == "zero" ? 0.0 : z));
    started_ = true;
  }
  const KfNoise n = kf_noise(common_, alpha, beta, v);
  kf_.step(w, z, dt, n.q_th, n.q_b, n.r, common_.joseph);
  angle_deg_ = kf_.th;
}

Diagnostics Kf::diagnostics() const { return {{"gain", kf_.k0}, {"bias_dps", kf_.b}, {"p_angle", kf_.p00}}; }

}  // namespace imubench
