#include "algorithms/fusion/limb_common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <typeinfo>

#include "algorithms/core/conventions.hpp"

namespace imubench {

double limb_projection_deg(const Vec3& u, LimbConvention c) {
  const double h = std::sqrt(u.y() * u.y() + u.z() * u.z());
  return rad2deg(c == LimbConvention::rig ? std::atan2(h, -u.x()) : std::atan2(-u.x(), h));
}

double limb_angle_of_quat_deg(const Quat& q_eb, LimbConvention c) {
  return limb_projection_deg(q_eb.normalized().conjugate() * Vec3::UnitZ(), c);
}

Quat limb_quat(double angle_deg, LimbConvention c) {
  const double pitch_deg = c == LimbConvention::rig ? 90.0 - angle_deg : angle_deg;
  return Quat(Eigen::AngleAxisd(deg2rad(pitch_deg), Vec3::UnitY()));
}

LimbVariances limb_record_variances(const ImuSeries& s, LimbConvention c) {
  RunningVariance z, w;
  for (std::size_t k = 0; k < s.size(); ++k) {
    z.add(limb_projection_deg(s.acc_b[k], c));
    w.add(limb_rate_dps(s.gyr_b[k], c));
  }
  return {z.variance(), w.variance(), z.n};
}

LimbInputs make_limb_inputs(const ImuSeries& s, LimbConvention c) {
  return limb_inputs_with(s, c, [&](std::size_t k) { return limb_projection_deg(s.acc_b[k], c); });
}

FilterOutput LimbFilter::run_batch(const ImuSeries& s, bool with_q, bool with_angle) {
  if (!takes_limb_inputs()) return run_streaming(s, with_q, with_angle);
  const std::shared_ptr<const LimbInputs> preset = std::move(preset_inputs_);
  preset_inputs_.reset();
  if (preset && preset->size() == s.size()) return run_limb(s, *preset, with_q);
  return run_limb(s, make_inputs(s), with_q);
}

std::vector<SharedInput> LimbFilter::shared_inputs() {
  if (!takes_limb_inputs()) return {};
  return {{"limb|" + choice_text(limb_convention_names(), conv_) + "|" + limb_inputs_key(),
           [this](const ImuSeries& s) -> std::shared_ptr<const void> { return std::make_shared<const LimbInputs>(make_inputs(s)); },
           [this](std::shared_ptr<const void> in) { preset_inputs_ = std::static_pointer_cast<const LimbInputs>(std::move(in)); }}};
}

FilterOutput LimbFilter::run_limb(const ImuSeries& s, const LimbInputs& in, bool with_q) {
  if (!takes_limb_inputs()) throw std::logic_error("run_limb: this filter has no batch path");
  if (in.conv != conv_ || in.size() != s.size() || in.measurement != limb_inputs_key())
    throw std::invalid_argument("run_limb: inputs of another series, convention or measurement");
  require_si(s, "orientation filter");
  prepare_limb(s, in);
  reset(s.fs_hz, nullptr);
  std::vector<double> angle_deg;
  angle_deg.reserve(s.size());
  run_recursion(in, angle_deg);
  return limb_output(std::move(angle_deg), with_q);
}

FilterOutput LimbFilter::limb_output(std::vector<double> angle_deg, bool with_q) const {
  FilterOutput out;
  out.angle_rad = std::move(angle_deg);
  if (with_q) {
    out.q_eb.reserve(out.angle_rad.size());
    for (double a : out.angle_rad) out.q_eb.push_back(limb_quat(a, conv_));
  }
  for (double& a : out.angle_rad) a = deg2rad(a);  // deg -> rad in place, as angle() gives it
  return out;
}

std::vector<FilterOutput> LimbFilter::run_lanes(const std::vector<OrientationFilter*>& lanes, const ImuSeries& s, bool with_q,
                                                bool with_angle) {
  std::vector<LimbFilter*> limbs;
  for (OrientationFilter* f : lanes) {
    auto* l = dynamic_cast<LimbFilter*>(f);
    if (l == nullptr || typeid(*l) != typeid(*this) || !l->takes_limb_inputs() || l->conv_ != conv_ ||
        l->limb_inputs_key() != limb_inputs_key())
      return OrientationFilter::run_lanes(lanes, s, with_q, with_angle);
    limbs.push_back(l);
  }
  if (limbs.empty()) return {};
  std::shared_ptr<const LimbInputs> in = std::move(limbs.front()->preset_inputs_);
  for (LimbFilter* l : limbs) l->preset_inputs_.reset();
  if (!in || in->size() != s.size() || in->conv != conv_ || in->measurement != limb_inputs_key())
    in = std::make_shared<const LimbInputs>(make_inputs(s));
  require_si(s, "orientation filter");
  for (LimbFilter* l : limbs) {
    l->prepare_limb(s, *in);
    l->reset(s.fs_hz, nullptr);
  }
  std::vector<std::vector<double>> angle_deg(limbs.size());
  for (auto& a : angle_deg) a.reserve(s.size());
  run_recursion_lanes(limbs, *in, angle_deg);
  std::vector<FilterOutput> out;
  out.reserve(limbs.size());
  for (std::size_t i = 0; i < limbs.size(); ++i) out.push_back(limbs[i]->limb_output(std::move(angle_deg[i]), with_q));
  return out;
}

void LimbFilter::run_recursion_lanes(const std::vector<LimbFilter*>& lanes, const LimbInputs& in,
                                     std::vector<std::vector<double>>& angle_deg) {
  for (std::size_t i = 0; i < lanes.size(); ++i) lanes[i]->run_recursion(in, angle_deg[i]);
}

namespace {
// A noise-free record has zero variances; a tiny floor keeps R and Q positive (no 0/0 gain).
constexpr double kVarianceFloor = 1e-12;
}  // namespace

bool LimbVarianceSource::constant(LimbVariances& v) const {
  if (!have_record_) return false;
  v = {std::max(record_.var_z, kVarianceFloor), std::max(record_.var_w, kVarianceFloor)};
  return true;
}

LimbVariances LimbVarianceSource::update(double z, double w, double dt) {
  constexpr double kFloor = kVarianceFloor;
  if (have_record_) return {std::max(record_.var_z, kFloor), std::max(record_.var_w, kFloor)};
  if (t_ < causal_s_ || z_.n < 2) {
    z_.add(z);
    w_.add(w);
    t_ += dt;
  }
  return {std::max(z_.variance(), kFloor), std::max(w_.variance(), kFloor)};
}

}  // namespace imubench
