// Detection study (spec-detection §3): per signal and non-threshold grid cell, one detector pass;
// the per-signal optimum threshold by an exact sweep over every cut between distinct score values
// (midpoint of the best interval, ties to the lower threshold); confusion counts at the common
// thresholds (201 pooled quantiles of the first 20 signals' scores, a deterministic first pass that
// every process and shard repeats) for TAGP, held-out and transfer.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

namespace {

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

  Family family() const override { return Family::detector; }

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
    if (det->threshold_dependent()) {  // fsd/ltsd: the threshold is a grid parameter (the fastest axis)
      best = cached_scores(item, a, params, *det).sweep(ref, {th}).front();
    } else {  // exact per-signal optimum over every cut, and the counts at the common thresholds
      const auto score = det->score(s);
      const BestThreshold b = best_threshold(score, ref);
      th = b.threshold;
      best = b.counts;
      area = auc_mann_whitney(score, ref);
      ev.counts = sorted_sweep(score, ref, thresholds_for(a, e, params));
    }
    const DetectionMetrics r = detection_metrics(best);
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

  /// The detector's spectra of one (signal, non-threshold parameters), kept per thread across the
  /// consecutive grid points that differ only in the threshold.
  static const ScoreCache& cached_scores(const SourceItem& item, std::size_t a, const ParamSet& params, const MotionDetector& det) {
    struct Slot {
      const ImuSeries* series = nullptr;
      std::string id;
      std::uint64_t seed = 0;
      std::size_t algorithm = SIZE_MAX;
      ParamSet key;
      std::unique_ptr<ScoreCache> cache;
    };
    thread_local Slot slot;
    ParamSet key = params;
    key.erase("threshold");
    const ImuSeries& s = item.sets.front();
    if (!slot.cache || slot.series != &s || slot.id != item.id || slot.seed != item.data_seed || slot.algorithm != a || slot.key != key) {
      slot.cache = det.prepare(s);
      slot.series = &s;
      slot.id = item.id;
      slot.seed = item.data_seed;
      slot.algorithm = a;
      slot.key = std::move(key);
    }
    return *slot.cache;
  }

  const ExperimentConfig& cfg_;
  std::string metric_;
  std::size_t common_trials_ = 20, quantiles_ = 201;
  std::vector<std::vector<std::vector<double>>> thresholds_;  // [algorithm][grid cell]
};

}  // namespace

std::unique_ptr<Study> make_detection_study(const ExperimentConfig& cfg) { return std::make_unique<DetectionStudy>(cfg); }

}  // namespace imubench::engine
