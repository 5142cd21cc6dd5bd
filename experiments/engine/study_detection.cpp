// Detection study (spec-detection §3): per signal and non-threshold grid cell, one detector pass;
// the per-signal optimum threshold by an exact sweep over every cut between distinct score values
// (midpoint of the best interval, ties to the lower threshold); confusion counts at the common
// thresholds (201 pooled quantiles of the first 20 signals' scores, a deterministic first pass that
// every process and shard repeats) for TAGP, held-out and transfer.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "algorithms/registry.hpp"
#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

namespace {

struct Rates {
  double accuracy, correlation, tpr, fpr, f1;
};

Rates rates(const Confusion& c) {
  const double tp = c.tp, tn = c.tn, fp = c.fp, fn = c.fn, n = tp + tn + fp + fn;
  Rates r{};
  r.accuracy = n > 0 ? (tp + tn) / n : NAN;
  const double den = std::sqrt((tp + fp) * (tp + fn) * (tn + fp) * (tn + fn));
  r.correlation = den > 0 ? (tp * tn - fp * fn) / den : NAN;  // phi = MCC; NaN when either marker is constant
  r.tpr = tp + fn > 0 ? tp / (tp + fn) : NAN;
  r.fpr = fp + tn > 0 ? fp / (fp + tn) : NAN;
  r.f1 = 2 * tp + fp + fn > 0 ? 2 * tp / (2 * tp + fp + fn) : NAN;
  return r;
}

/// Mann–Whitney AUC of the score against the reference (ties count 1/2).
double auc(const std::vector<double>& score, const std::vector<std::uint8_t>& ref) {
  std::vector<std::size_t> o(score.size());
  std::iota(o.begin(), o.end(), std::size_t{0});
  std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
  double rank_sum = 0, pos = 0;
  for (std::size_t i = 0; i < o.size();) {
    std::size_t j = i;
    while (j < o.size() && score[o[j]] == score[o[i]]) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + j + 1);  // 1-based average rank
    for (std::size_t k = i; k < j; ++k)
      if (ref[o[k]]) { rank_sum += mid_rank; pos += 1; }
    i = j;
  }
  const double neg = static_cast<double>(score.size()) - pos;
  if (pos == 0 || neg == 0) return NAN;
  return (rank_sum - pos * (pos + 1) / 2) / (pos * neg);
}

/// Exact best accuracy over every cut (score > th is active); th = midpoint of the best interval.
std::pair<double, Confusion> best_cut(const std::vector<double>& score, const std::vector<std::uint8_t>& ref) {
  std::vector<double> sorted = score;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> cuts;
  cuts.push_back(sorted.front() - 1.0);  // everything active
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] != sorted[i - 1]) cuts.push_back(0.5 * (sorted[i] + sorted[i - 1]));
  cuts.push_back(sorted.back());  // everything rest
  const auto conf = sorted_sweep(score, ref, cuts);
  std::size_t best = 0;
  for (std::size_t i = 1; i < conf.size(); ++i)
    if (conf[i].tp + conf[i].tn > conf[best].tp + conf[best].tn) best = i;
  return {cuts[best], conf[best]};
}

class DetectionStudy final : public Study {
 public:
  explicit DetectionStudy(const ExperimentConfig& cfg) : cfg_(cfg) {
    for (const auto& [k, v] : cfg.metric_options) {
      const std::string key(k.str());
      if (key != "name" && key != "common_trials" && key != "quantiles")
        throw ConfigError(where(cfg.path, &v) + "metric." + key + ": unknown key (allowed: name, common_trials, quantiles)");
      if (key != "name" && (!v.is_integer() || *v.value<std::int64_t>() < 2))
        throw ConfigError(where(cfg.path, &v) + "metric." + key + ": must be an integer >= 2");
    }
    if (const auto* n = cfg.metric_options.get("common_trials")) common_trials_ = static_cast<std::size_t>(*n->value<std::int64_t>());
    if (const auto* n = cfg.metric_options.get("quantiles")) quantiles_ = static_cast<std::size_t>(*n->value<std::int64_t>());
    metric_ = cfg.metric.empty() ? default_metric() : cfg.metric;
    if (metric_ != "accuracy") throw ConfigError(cfg.path + ": metric: the detection study optimises accuracy (got '" + metric_ + "')");
  }

  std::string default_metric() const override { return "accuracy"; }
  bool maximize(const std::string& m) const override { return m != "fpr"; }

  void check(const AlgorithmEntry& e) const override {
    const AlgorithmInfo* info = find_algorithm(e.name);
    if (info == nullptr || info->family != Family::detector)
      throw ConfigError(e.where + "algorithm '" + e.name + "' is not a detector (known: " + algorithm_names(Family::detector) + ")");
  }

  void prepare(const Source& source, const std::vector<AlgorithmEntry>& algos) override {
    thresholds_.assign(algos.size(), {});
    const std::size_t n_first = std::min(common_trials_, source.trials());
    std::vector<SourceItem> items;
    for (std::size_t c = 0; c < source.cells(); ++c)
      for (std::size_t t = 0; t < n_first; ++t) items.push_back(source.load(c * source.trials() + t));
    for (std::size_t a = 0; a < algos.size(); ++a) {
      const auto& e = algos[a];
      thresholds_[a].resize(e.grid_size());
      std::vector<std::vector<double>> per_cell(e.grid_size());
#pragma omp parallel for schedule(dynamic)
      for (std::size_t g = 0; g < e.grid_size(); ++g) {
        auto det = make_detector(e.name, e.grid_point(g));
        if (det->threshold_dependent()) continue;  // evaluated at its own threshold grid
        std::vector<double> pooled;
        for (const auto& it : items) {
          const auto sc = det->score(it.sets.front());
          pooled.insert(pooled.end(), sc.begin(), sc.end());
        }
        std::sort(pooled.begin(), pooled.end());
        std::vector<double> th;
        for (std::size_t q = 0; q < quantiles_ && !pooled.empty(); ++q) {
          const double p = static_cast<double>(q) / static_cast<double>(quantiles_ - 1);
          th.push_back(pooled[static_cast<std::size_t>(std::llround(p * static_cast<double>(pooled.size() - 1)))]);
        }
        th.erase(std::unique(th.begin(), th.end()), th.end());
        per_cell[g] = std::move(th);
      }
      thresholds_[a] = std::move(per_cell);
    }
  }

  const std::vector<double>& common_thresholds(std::size_t a, std::size_t g) const override { return thresholds_.at(a).at(g); }

  Evaluation evaluate(const SourceItem& item, std::size_t a, const AlgorithmEntry& e, const ParamSet& params) const override {
    Evaluation ev;
    const ImuSeries& s = item.sets.front();
    if (!s.truth || s.truth->active.size() != s.size()) {
      ev.status = Status::failed("no_truth", "the source has no activity reference (truth.active)");
      return ev;
    }
    const auto& ref = s.truth->active;
    auto det = make_detector(e.name, params);
    Confusion best;
    double th = det->threshold(), area = NAN;
    if (det->threshold_dependent()) {
      const auto c = det->sweep(s, ref, {th});
      best = c.front();
    } else {
      const auto score = det->score(s);
      std::tie(th, best) = best_cut(score, ref);
      area = auc(score, ref);
      // the grid cell index is recovered from the parameters' position in the grid
      ev.counts = sorted_sweep(score, ref, thresholds_for(a, e, params));
    }
    const Rates r = rates(best);
    ev.metrics = {{"accuracy", r.accuracy}, {"correlation", r.correlation}, {"threshold", th}, {"tpr", r.tpr},
                  {"fpr", r.fpr},           {"f1", r.f1},                   {"auc", area}};
    return ev;
  }

 private:
  const std::vector<double>& thresholds_for(std::size_t a, const AlgorithmEntry& e, const ParamSet& params) const {
    for (std::size_t g = 0; g < e.grid_size(); ++g)
      if (e.grid_point(g) == params) return thresholds_.at(a).at(g);
    static const std::vector<double> none;
    return none;
  }

  const ExperimentConfig& cfg_;
  std::string metric_;
  std::size_t common_trials_ = 20, quantiles_ = 201;
  std::vector<std::vector<std::vector<double>>> thresholds_;  // [algorithm][grid cell]
};

}  // namespace

std::unique_ptr<Study> make_detection_study(const ExperimentConfig& cfg) { return std::make_unique<DetectionStudy>(cfg); }

}  // namespace imubench::engine
