#include "algorithms/fusion/kf_dynamic.hpp"

namespace imubench {

const ParamTable<KfDynamic::Params>& KfDynamic::param_table() {
  static const ParamTable<Params> t{IMUBENCH_KF_GATED_FIELDS(Params), IMUBENCH_MARKER_FIELDS(Params),
                                    IMUBENCH_KF_RUN_FIELDS(Params)};
  return t;
}

namespace {
Kf::Params kf_part(const KfCommonParams& c) {
  Kf::Params k;
  static_cast<KfCommonParams&>(k) = c;
  // the two sets are scaled-form (α, β); the absolute form has no gated variant
  if (k.form != KfCommonParams::Form::inmed2014) k.form = KfCommonParams::Form::scaled;
  return k;
}
}  // namespace

KfDynamic::KfDynamic(const Params& p, const DetectorFactory& detectors)
    : Kf(kf_part(p)), sets_(p), marker_(p, detectors), rq_(p.switching == KfGatedSets::Switching::RQ) {
  check_kf_scale(common_, "alpha1", p.alpha1), check_kf_scale(common_, "alpha2", p.alpha2);
  if (rq_) check_kf_scale(common_, "beta1", p.beta1), check_kf_scale(common_, "beta2", p.beta2);
}

Descriptor KfDynamic::describe() {
  Descriptor d = LimbFilter::describe();
  d.lane_params = {"alpha1", "alpha2", "beta1", "beta2"};
  return d;
}

// gated_step()'s sets: (α1, β1) smooth, (α2, β2) intense, β = 1 unless switch = "RQ".
std::vector<std::pair<double, double>> KfDynamic::noise_sets() const {
  return {{sets_.alpha1, rq_ ? sets_.beta1 : 1.0}, {sets_.alpha2, rq_ ? sets_.beta2 : 1.0}};
}

std::vector<std::uint8_t> KfDynamic::noise_set_sequence(std::size_t n) {
  std::vector<std::uint8_t> set(n);
  for (std::size_t k = 0; k < n; ++k) set[k] = marker_.next() != 0 ? 1 : 0;
  return set;
}

bool KfDynamic::same_lane_model(const Kf& o) const {
  const auto& d = static_cast<const KfDynamic&>(o);  // a filter of this class (run_lanes checked it)
  return Kf::same_lane_model(o) && d.rq_ == rq_ && d.marker_.key() == marker_.key();
}

std::vector<SharedInput> KfDynamic::shared_inputs() {
  std::vector<SharedInput> in = Kf::shared_inputs();
  in.insert(in.begin(), marker_.shared_input());
  return in;
}

void KfDynamic::prepare(const ImuSeries& s) {
  Kf::prepare(s);
  marker_.prepare(s);
}

void KfDynamic::prepare_limb(const ImuSeries& s, const LimbInputs& in) {
  Kf::prepare_limb(s, in);
  marker_.prepare(s);
}

void KfDynamic::run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) {
  for (std::size_t k = 0; k < in.size(); ++k) {
    gated_step(in.w_dps[k], in.z_deg[k], in.dt_s[k]);
    angle_deg.push_back(angle_deg_);
  }
}

void KfDynamic::reset(double fs_hz, const Quat* initial) {
  Kf::reset(fs_hz, initial);
  marker_.reset();
}

void KfDynamic::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* mag_b, double dt) {
  gated_step(limb_rate_dps(gyr_b, conv_), measure(acc_b, mag_b), dt);
}

void KfDynamic::gated_step(double w, double z, double dt) {
  const bool intense = marker_.next() != 0;
  const double alpha = intense ? sets_.alpha2 : sets_.alpha1;
  const double beta = rq_ ? (intense ? sets_.beta2 : sets_.beta1) : 1.0;
  step(w, z, dt, alpha, beta);
}

}  // namespace imubench
