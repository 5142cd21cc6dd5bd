#include "algorithms/fusion/adaptive_filter.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/core/param_lanes.hpp"
#include "algorithms/fusion/adaptive_lanes.hpp"

namespace imubench {

namespace {
AdaptiveKernelParams kernel_params(const AdaptiveParams& p, AdaptiveKind kind) {
  if (p.lambda > 1.0 && !p.allow_lambda_gt1)
    throw ParamError("parameter 'lambda' = " + std::to_string(p.lambda) + " > 1 needs allow_lambda_gt1 = true");
  AdaptiveKernelParams k;
  k.kind = kind;
  k.L = static_cast<std::size_t>(p.L);
  k.mu = p.mu, k.eps = p.eps, k.rho = p.rho, k.lambda = p.lambda;
  k.p0 = p.delta;
  if (p.delta_semantics == AdaptiveParams::DeltaSemantics::toolbox) {
    if (kind == AdaptiveKind::hrls) k.p0 = p.delta * p.delta;                   // S(0) = δI
    if (kind == AdaptiveKind::qrdrls) k.p0 = 1.0 / (p.delta * p.delta);         // R(0) = δI
  }
  return k;
}
}  // namespace

Descriptor AdaptiveLimbFilter::describe() {
  Descriptor d = LimbFilter::describe();
  d.tests.params = {{"offset_deg", 300.0}};
  return d;
}

Descriptor AdaptiveLimbFilter::describe_rls(bool long_filters) {
  Descriptor d = describe();
  d.tests.ramp_lag_samples = 0.99 / (1.0 - 0.99);
  if (long_filters)
    for (std::int64_t L : {5, 10}) d.bench.push_back({"L=" + std::to_string(L), {{"L", L}, {"offset_deg", 300.0}}});
  d.bench_batch_variants = true;
  return d;
}

std::vector<std::string> AdaptiveLimbFilter::lane_params_of(AdaptiveKind kind) {
  if (kind == AdaptiveKind::lms || kind == AdaptiveKind::nlms || kind == AdaptiveKind::mnlms) return {"mu", "eps", "rho"};
  if (adaptive_kind_has_lanes(kind)) return {"delta", "lambda"};
  return {};
}

AdaptiveLimbFilter::AdaptiveLimbFilter(const AdaptiveParams& p, AdaptiveKind kind, bool drift)
    : LimbFilter(p.convention), p_(p), drift_(drift), kernel_(kernel_params(p, kind)), offset_(p.offset_deg) {}

template <class Ta, class Wdt>
void AdaptiveLimbFilter::scan_record(std::size_t size, Ta ta_of, Wdt wdt_of) {
  offset_ = p_.offset_deg;
  have_line_ = false;
  const bool record_min = p_.offset_rule == AdaptiveParams::OffsetRule::record_min;
  const bool line = drift_ && p_.detrend == AdaptiveParams::Detrend::line && size >= 2;
  if (!record_min && !line) return;
  // θg(k) as step() integrates it, and the least-squares line of the drift b(k) = θg(k) − θa(k)
  // (non-causal, as documented).
  double tg = 0.0, lo = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < size; ++k) {
    const double ta = ta_of(k);
    if (k == 0) tg = ta;
    tg += wdt_of(k);
    lo = std::min(lo, tg);
    const double x = static_cast<double>(k), y = tg - ta;
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  if (record_min) offset_ = p_.offset_deg - lo;
  if (!line) return;
  const double n = static_cast<double>(size);
  const double den = n * sxx - sx * sx;
  line_b_ = den != 0.0 ? (n * sxy - sx * sy) / den : 0.0;
  line_a_ = (sy - line_b_ * sx) / n;
  have_line_ = true;
}

void AdaptiveLimbFilter::prepare(const ImuSeries& s) {
  scan_record(
      s.size(), [&](std::size_t k) { return limb_projection_deg(s.acc_b[k], conv_); },
      [&](std::size_t k) { return limb_rate_dps(s.gyr_b[k], conv_) * s.dt(k); });
}

void AdaptiveLimbFilter::prepare_limb(const ImuSeries& /*series*/, const LimbInputs& in) {
  scan_record(
      in.size(), [&](std::size_t k) { return in.z_deg[k]; }, [&](std::size_t k) { return in.w_dps[k] * in.dt_s[k]; });
}

void AdaptiveLimbFilter::run_recursion(const LimbInputs& in, std::vector<double>& angle_deg) {
  for (std::size_t k = 0; k < in.size(); ++k) {
    step(in.z_deg[k], in.w_dps[k], in.dt_s[k]);
    angle_deg.push_back(angle_deg_);
  }
}

void AdaptiveLimbFilter::reset(double /*fs_hz*/, const Quat* initial) {
  kernel_.reset();
  u_.assign(static_cast<std::size_t>(p_.L), 0.0);
  started_ = false, diverged_ = false;
  n_ = 0;
  if (initial != nullptr) theta_g_ = limb_angle_of_quat_deg(*initial, conv_), started_ = true;
  angle_deg_ = 0.0;
}

void AdaptiveLimbFilter::update(const Vec3& gyr_b, const Vec3& acc_b, const Vec3* /*mag_b*/, double dt) {
  step(limb_projection_deg(acc_b, conv_), limb_rate_dps(gyr_b, conv_), dt);
}

void AdaptiveLimbFilter::step(double ta, double w, double dt) {
  if (!started_) theta_g_ = ta, started_ = true;
  theta_g_ += w * dt;
  for (std::size_t i = u_.size() - 1; i > 0; --i) u_[i] = u_[i - 1];
  u_[0] = theta_g_ + offset_;
  angle_deg_ = angle_of(kernel_.step(u_.data(), desired(ta, theta_g_, n_)), theta_g_);
  if (!std::isfinite(angle_deg_)) diverged_ = true;
  ++n_;
}

bool AdaptiveLimbFilter::same_inputs(const AdaptiveLimbFilter& o) const {
  return o.drift_ == drift_ && o.p_.L == p_.L && o.offset_ == offset_ && o.have_line_ == have_line_ && o.line_a_ == line_a_ &&
         o.line_b_ == line_b_ && o.kernel_.kind() == kernel_.kind();
}

void AdaptiveLimbFilter::run_recursion_lanes(const std::vector<LimbFilter*>& lanes, const LimbInputs& in,
                                             std::vector<std::vector<double>>& angle_deg) {
  std::vector<AdaptiveLimbFilter*> f;
  for (LimbFilter* l : lanes) f.push_back(static_cast<AdaptiveLimbFilter*>(l));  // run_lanes checked the class
  const AdaptiveLimbFilter& f0 = *f.front();
  const bool laned = adaptive_kind_has_lanes(f0.kernel_.kind()) &&
                     std::all_of(f.begin(), f.end(), [&](const AdaptiveLimbFilter* o) { return f0.same_inputs(*o); });
  if (!laned) return LimbFilter::run_recursion_lanes(lanes, in, angle_deg);
  // step()'s kernel inputs, the same for every lane: θg + c enters the regressor, the desired value.
  const std::size_t n = in.size();
  std::vector<double> x(n), d(n), tg(n);
  double theta = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0) theta = in.z_deg[k];
    theta += in.w_dps[k] * in.dt_s[k];
    tg[k] = theta, x[k] = theta + f0.offset_, d[k] = f0.desired(in.z_deg[k], theta, k);
  }
  std::vector<double> y(n * kParamLanes);
  for (std::size_t c = 0; c < f.size(); c += kParamLanes) {
    const std::size_t m = std::min(kParamLanes, f.size() - c);
    std::vector<const AdaptiveKernel*> kernels;
    for (std::size_t i = 0; i < m; ++i) kernels.push_back(&f[c + i]->kernel_);
    run_adaptive_lanes(kernels, x.data(), d.data(), n, y.data(), param_lane_level());
    for (std::size_t i = 0; i < m; ++i) {
      AdaptiveLimbFilter& fi = *f[c + i];
      for (std::size_t k = 0; k < n; ++k) angle_deg[c + i].push_back(fi.angle_of(y[k * kParamLanes + i], tg[k]));
      for (double a : angle_deg[c + i]) fi.diverged_ = fi.diverged_ || !std::isfinite(a);
      if (n > 0) fi.angle_deg_ = angle_deg[c + i].back(), fi.theta_g_ = theta, fi.started_ = true;
      fi.n_ = n;
    }
  }
}

}  // namespace imubench
