// Orientation study (docs/studies/orientation.md#common-conventions, #broad): 1-D limb-angle RMSE in degrees after a warm-up,
// or the BROAD errors (total / heading / inclination, RMS over the samples with movement set).
// metric.rate_rms_above_dps / rate_rms_below_dps score only the samples whose reference-rate RMS
// (centred 41 samples, docs/studies/detection.md#real-recordings-and-their-references) is above / below the value: the rig's intense and
// smooth segments (docs/studies/orientation.md#smooth-and-intense-segments; 50 and 20 deg/s, so the transition band counts in neither).
#include <cmath>
#include <fmt/format.h>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "experiments/datasets/reference_rules.hpp"
#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

namespace {

// What a filter shares across parameter sets (its marker, QUEST attitudes, 1-D inputs) is the same
// for every evaluation of a signal: computed once per work item, under the filter's own keys.
void share_inputs(OrientationFilter& f, const SourceItem& item) {
  for (SharedInput& in : f.shared_inputs()) {
    auto& slot = item.cached[in.key];
    if (!slot) slot = in.compute(item.sets.front());
    in.use(slot);
  }
}

FilterOutput run_filter(OrientationFilter& f, const SourceItem& item, bool with_q, bool with_angle) {
  share_inputs(f, item);
  return f.run(item.sets.front(), with_q, with_angle);
}

class OrientationStudy final : public Study {
 public:
  explicit OrientationStudy(const ExperimentConfig& cfg) {
    const auto& o = cfg.metric_options;
    for (const auto& [k, v] : o) {
      const std::string key(k.str());
      if (key != "name" && key != "warmup_s" && key != "mask" && key != "rate_rms_above_dps" && key != "rate_rms_below_dps")
        throw ConfigError(where(cfg.path, &v) + "metric." + key +
                          ": unknown key (allowed: name, warmup_s, mask, rate_rms_above_dps, rate_rms_below_dps)");
    }
    for (auto [key, dst] : {std::pair{"rate_rms_above_dps", &rate_above_}, {"rate_rms_below_dps", &rate_below_}})
      if (const auto* n = o.get(key)) {
        if (!n->is_number() || !(*n->value<double>() >= 0) || std::isinf(*n->value<double>()))
          throw ConfigError(where(cfg.path, n) + "metric." + key + ": must be a finite number >= 0 (deg/s)");
        *dst = *n->value<double>();
      }
    if (const auto* n = o.get("warmup_s")) {
      if (!n->is_number() || !(*n->value<double>() >= 0) || std::isinf(*n->value<double>()))
        throw ConfigError(where(cfg.path, n) + "metric.warmup_s: must be a finite number >= 0");
      warmup_s_ = *n->value<double>();
    }
    if (const auto* n = o.get("mask")) {
      if (!n->is_string()) throw ConfigError(where(cfg.path, n) + "metric.mask: must be a string");
      mask_ = std::string(*n->value<std::string>());
      if (mask_ != "all" && mask_ != "active")
        throw ConfigError(where(cfg.path, n) + "metric.mask: must be all or active (BROAD: samples with movement set)");
    }
    metric_ = cfg.metric.empty() ? default_metric() : cfg.metric;
    if (metric_ != "rmse_deg" && metric_ != "total_deg" && metric_ != "heading_deg" && metric_ != "inclination_deg")
      throw ConfigError(cfg.metric_where + "metric: '" + metric_ +
                        "' is not an orientation metric (rmse_deg, total_deg, heading_deg, inclination_deg)");
  }

  std::string default_metric() const override { return "rmse_deg"; }
  bool maximize(const std::string&) const override { return false; }

  Family family() const override { return Family::filter; }

  Evaluation evaluate(const SourceItem& item, std::size_t, const AlgorithmEntry& e, const ParamSet& params) const override {
    Evaluation ev;
    const ImuSeries& s = item.sets.front();
    if (!s.truth) {
      ev.status = Status::failed("no_truth", "the source has no reference orientation");
      return ev;
    }
    auto filter = make_filter(e.name, params);
    return score(item, e, *filter, run_filter(*filter, item, metric_ != "rmse_deg", metric_ == "rmse_deg"));
  }

  // One filter per grid point, run together in the filter's parameter lanes, each scored as evaluate() scores it.
  std::vector<Evaluation> evaluate_lanes(const SourceItem& item, std::size_t a, const AlgorithmEntry& e,
                                         const std::vector<ParamSet>& params) const override {
    if (!item.sets.front().truth || params.size() < 2) return Study::evaluate_lanes(item, a, e, params);
    std::vector<std::unique_ptr<OrientationFilter>> filters;
    std::vector<OrientationFilter*> lanes;
    for (const ParamSet& ps : params) {
      lanes.push_back(filters.emplace_back(make_filter(e.name, ps)).get());
      share_inputs(*lanes.back(), item);
    }
    const std::vector<FilterOutput> outs = lanes.front()->run_lanes(lanes, item.sets.front(), metric_ != "rmse_deg", metric_ == "rmse_deg");
    std::vector<Evaluation> evs;
    for (std::size_t i = 0; i < lanes.size(); ++i) evs.push_back(score(item, e, *lanes[i], outs[i]));
    return evs;
  }

 private:
  /// The metrics of the output of `filter` (a filter of entry e) on the item (its truth checked
  /// present by the caller).
  Evaluation score(const SourceItem& item, const AlgorithmEntry& e, const OrientationFilter& filter, const FilterOutput& out) const {
    Evaluation ev;
    const ImuSeries& s = item.sets.front();
    const Truth& tr = *s.truth;
    const double t0 = s.t_s.empty() ? 0.0 : s.t_s.front();
    std::vector<double> rate_rms;
    if (std::isfinite(rate_above_) || std::isfinite(rate_below_)) {
      if (tr.angle_rate_rad_s.size() != s.size()) {
        ev.status = Status::failed("no_truth", "rate_rms_* needs a reference angle rate (truth.angle_rate_rad_s)");
        return ev;
      }
      std::vector<double> r(s.size());
      for (std::size_t k = 0; k < s.size(); ++k) r[k] = rad2deg(tr.angle_rate_rad_s[k]);
      rate_rms = datasets::centred_rms(r, 41);
    }
    auto counted = [&](std::size_t k) {
      if (s.t_s[k] - t0 < warmup_s_ - 1e-9) return false;
      if (!rate_rms.empty() && !(rate_rms[k] > rate_above_ || rate_rms[k] < rate_below_)) return false;
      return mask_ == "all" || tr.active.empty() || tr.active[k] != 0;
    };
    if (metric_ == "rmse_deg") {
      if (tr.angle_rad.size() != s.size()) {
        ev.status = Status::failed("no_truth", "rmse_deg needs a reference angle (truth.angle_rad)");
        return ev;
      }
      double sum = 0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < s.size(); ++k) {
        if (!counted(k) || !std::isfinite(tr.angle_rad[k])) continue;
        const double err = rad2deg(out.angle_rad[k] - tr.angle_rad[k]);
        ev.residuals.push_back(err);
        sum += err * err;
        ++n;
      }
      const double rmse = n ? std::sqrt(sum / static_cast<double>(n)) : NAN;
      ev.metrics.push_back({"rmse_deg", std::isfinite(rmse) ? rmse : NAN});
      if (n == 0)
        ev.status = no_samples(s);
      else if (!std::isfinite(rmse))
        ev.status = Status::failed("diverged", "non-finite angle estimate");
      return ev;
    }
    if (tr.q_eb.size() != s.size()) {
      ev.status = Status::failed("no_truth", metric_ + " needs a reference orientation (truth.q_eb)");
      return ev;
    }
    // 6D filters have no heading reference: remove the circular-mean heading offset over the scored
    // samples first (docs/studies/orientation.md#broad, "total (offset removed)"); 9D filters are scored as they are.
    Quat offset = Quat::Identity();
    const bool limb_angle = find_algorithm(e.name)->descriptor.kind == AlgorithmKind::limb_angle_filter;
    if (!filter.uses_mag() && !limb_angle) {
      double sc = 0, ss = 0;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const Quat& q = tr.q_eb[k];
        if (!counted(k) || !std::isfinite(q.w())) continue;
        Quat d = (out.q_eb[k].normalized() * q.normalized().conjugate()).normalized();
        if (d.w() < 0) d.coeffs() = -d.coeffs();
        const double h = 2.0 * std::atan2(d.z(), d.w());
        sc += std::cos(h), ss += std::sin(h);
      }
      offset = Quat(Eigen::AngleAxisd(-std::atan2(ss, sc), Vec3::UnitZ()));
    }
    double st = 0, sh = 0, si = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Quat& q = tr.q_eb[k];
      if (!counted(k) || !std::isfinite(q.w())) continue;
      const AttitudeError err = attitude_error(offset * out.q_eb[k], q);
      st += err.total_rad * err.total_rad;
      sh += err.heading_rad * err.heading_rad;
      si += err.inclination_rad * err.inclination_rad;
      const double r = metric_ == "total_deg" ? err.total_rad : metric_ == "heading_deg" ? err.heading_rad : err.inclination_rad;
      ev.residuals.push_back(rad2deg(r));
      ++n;
    }
    auto rms = [&](double x) { return n ? rad2deg(std::sqrt(x / static_cast<double>(n))) : NAN; };
    const double total = rms(st), heading = rms(sh), incl = rms(si);
    const double headline = metric_ == "total_deg" ? total : metric_ == "heading_deg" ? heading : incl;
    ev.metrics.push_back({metric_, headline});
    for (const auto& [name, v] : {std::pair{"total_deg", total}, {"heading_deg", heading}, {"inclination_deg", incl}})
      if (name != metric_) ev.metrics.push_back({name, v});
    if (n == 0)
      ev.status = no_samples(s);
    else if (!std::isfinite(headline))
      ev.status = Status::failed("diverged", "non-finite orientation estimate");
    return ev;
  }

  /// No sample is scored (the warm-up covers the signal, the mask or the rate band leaves nothing, or
  /// the reference is never finite): a status of its own, not a divergence, and no residual reaches a tuner.
  Status no_samples(const ImuSeries& s) const {
    const double dur = s.t_s.empty() ? 0.0 : s.t_s.back() - s.t_s.front();
    return Status::failed("no_samples", fmt::format("no sample is scored ({} s signal, warm-up {} s, mask {})", dur, warmup_s_, mask_));
  }

  std::string metric_;
  double warmup_s_ = 0.0;
  std::string mask_ = "active";
  double rate_above_ = NAN, rate_below_ = NAN;  // deg/s; NaN = not set
};

}  // namespace

std::unique_ptr<Study> make_orientation_study(const ExperimentConfig& cfg) { return std::make_unique<OrientationStudy>(cfg); }

}  // namespace imubench::engine
