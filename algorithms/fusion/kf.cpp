#include "algorithms/fusion/kf.hpp"

#include <algorithm>
#include <string>

#include "algorithms/core/conventions.hpp"
#include "algorithms/fusion/angle_kalman_lanes.hpp"

namespace imubench {

namespace {
// P0 = I in the author's radians, in the degrees this filter computes in.
constexpr double kInmedP0 = kRadToDeg * kRadToDeg;
}  // namespace

void check_kf_scale(const KfCommonParams& p, const char* name, double v) {
  if (p.form != KfCommonParams::Form::inmed2014 && !(v > 0.0))
    throw ParamError(std::string("parameter '") + name + "' = " + param_value_str(v) +
                     " must be > 0 (zero or negative only with form = \"inmed2014\", the author's unconstrained search)");
}

KfNoise kf_noise(const KfCommonParams& p, double alpha, double beta, const LimbVariances& v) {
  if (p.form == KfCommonParams::Form::absolute) return {p.var_angle, p.var_bias, p.sz};
  return {beta * v.var_w, beta * v.var_z, alpha * v.var_z};
}

const ParamTable<Kf::Params>& Kf::param_table() {
  static const ParamTable<Params> t{IMUBENCH_KF_COMMON_FIELDS(Params)};
  return t;
}

Kf::Kf(const Params& p) : LimbFilter(p.convention), common_(p) {
  const bool inmed = p.form == KfCommonParams::Form::inmed2014;
  const bool causal = p.variance == KfCommonParams::Variance::causal;
  if (inmed && causal) throw ParamError("form = \"inmed2014\" uses the record variances: variance = \"causal\" does not apply");
  var_.configure(causal, p.causal_s, inmed);
  if (p.form != KfCommonParams::Form::absolute) check_kf_scale(p, "alpha", p.alpha), check_kf_scale(p, "beta", p.beta);
}

Descriptor Kf::describe() {
  Descriptor d = LimbFilter::describe();
  d.lane_params = {"alpha", "beta"};
  return d;
}

void Kf::start(double z) {
  if (common_.form == KfCommonParams::Form::inmed2014)
    kf_.init(0.0, kInmedP0);
  else
    kf_.init(have_initial_ ? initial_deg_ : (common_.init == KfCommonParams::Init::zero ? 0.0 : z));
  started_ = true;
}

void Kf::prepare(const ImuSeries& s) { var_.set_record(limb_record_variances(s, conv_)); }

void Kf::prepare_limb(const ImuSeries& /*series*/, const LimbInputs& in) { var_.set_record(in.record); }

void Kf::run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) {
  LimbVariances v;
  if (in.size() > 0 && var_.constant(v)) {  // step() with its per-sample constants hoisted
    const KfNoise n = common_.form == KfCommonParams::Form::absolute
                          ? KfNoise{common_.var_angle, common_.var_bias, common_.sz}
                          : KfNoise{common_.beta * v.var_w, common_.beta * v.var_z, common_.alpha * v.var_z};
    start(in.z_deg[0]);
    const std::size_t base = angle_deg.size();
    angle_deg.resize(base + in.size());
    kf_.run(in.w_dps.data(), in.z_deg.data(), in.dt_s.data(), in.size(), n.q_th, n.q_b, n.r, common_.joseph,
            angle_deg.data() + base);
    angle_deg_ = kf_.th;
    return;
  }
  for (std::size_t k = 0; k < in.size(); ++k) {
    step(in.w_dps[k], in.z_deg[k], in.dt_s[k], common_.alpha, common_.beta);
    angle_deg.push_back(angle_deg_);
  }
}

bool Kf::same_lane_model(const Kf& o) const {
  return o.common_.form == common_.form && o.common_.joseph == common_.joseph && o.common_.init == common_.init &&
         o.have_initial_ == have_initial_ && o.started_ == started_;
}

void Kf::run_recursion_lanes(const std::vector<LimbFilter*>& lanes, const LimbInputs& in, std::vector<std::vector<double>>& angle_deg) {
  std::vector<Kf*> f;
  for (LimbFilter* l : lanes) f.push_back(static_cast<Kf*>(l));  // run_lanes checked the class
  LimbVariances v;
  const auto constant_as_first = [&](const Kf* o) {
    LimbVariances vo;
    return o->var_.constant(vo) && vo.var_z == v.var_z && vo.var_w == v.var_w && f.front()->same_lane_model(*o);
  };
  if (in.size() == 0 || f.front()->common_.form == KfCommonParams::Form::absolute || !f.front()->var_.constant(v) ||
      !std::all_of(f.begin(), f.end(), constant_as_first))
    return LimbFilter::run_recursion_lanes(lanes, in, angle_deg);
  const std::size_t n = in.size();
  const std::vector<std::uint8_t> sets = f.front()->noise_set_sequence(n);
  std::vector<double> th(n * kParamLanes);
  for (std::size_t c = 0; c < f.size(); c += kParamLanes) {
    const std::size_t m = std::min(kParamLanes, f.size() - c);
    AngleKalmanLaneNoise noise;
    std::vector<const AngleKalman*> kalman;
    for (std::size_t i = 0; i < m; ++i) {
      Kf& fi = *f[c + i];
      fi.start(in.z_deg[0]);  // step()'s start on the first sample
      kalman.push_back(&fi.kf_);
      const std::vector<std::pair<double, double>> ab = fi.noise_sets();
      for (std::size_t s = 0; s < ab.size() && s < 2; ++s) {  // = step()'s noise terms of the set
        noise.q_th[s][i] = ab[s].second * v.var_w, noise.q_b[s][i] = ab[s].second * v.var_z, noise.r[s][i] = ab[s].first * v.var_z;
      }
    }
    run_angle_kalman_lanes(kalman, noise, in.w_dps.data(), in.z_deg.data(), in.dt_s.data(), sets.empty() ? nullptr : sets.data(), n,
                           f.front()->common_.joseph, th.data(), param_lane_level());
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t k = 0; k < n; ++k) angle_deg[c + i].push_back(th[k * kParamLanes + i]);
      f[c + i]->angle_deg_ = angle_deg[c + i].back();
    }
  }
}

void Kf::reset(double /*fs_hz*/, const Quat* initial) {
  var_.reset();
  started_ = false;
  have_initial_ = initial != nullptr;
  if (have_initial_) initial_deg_ = limb_angle_of_quat_deg(*initial, conv_);
  angle_deg_ = 0.0;
}

void Kf::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  step(limb_rate_dps(gyr_b, conv_), measure(acc_b, mag_b), dt, common_.alpha, common_.beta);
}

void Kf::step(double w, double z, double dt, double alpha, double beta) {
  const LimbVariances v = var_.update(z, w, dt);
  if (!started_) start(z);
  const KfNoise n = common_.form == KfCommonParams::Form::absolute
                        ? KfNoise{common_.var_angle, common_.var_bias, common_.sz}
                        : KfNoise{beta * v.var_w, beta * v.var_z, alpha * v.var_z};  // = kf_noise
  kf_.step(w, z, dt, n.q_th, n.q_b, n.r, common_.joseph);
  angle_deg_ = kf_.th;
}

}  // namespace imubench
