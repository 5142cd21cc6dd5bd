// Detection study (docs/studies/detection.md#metrics-and-sweep-protocol): per signal and non-threshold grid cell, one detector pass;
// the per-signal optimum threshold by an exact sweep over every cut between distinct score values
// (midpoint of the best interval, ties to the lower threshold); confusion counts at the common
// thresholds (201 pooled quantiles of the first 20 signals' scores, a deterministic first pass that
// every process and shard repeats) for TAGP, held-out and transfer; the fsd/ltsd TAGP and held-out
// thresholds are then refined in the summary by one more pass over the items per chosen grid point
// (refine_global, on the tuning items of each). With metric.agreement_rest = CHANNEL, every
// evaluation also reports `agreement`: the accuracy of its marker, at the threshold chosen on the
// reference, against a second marker (active = 1 − CHANNEL, a stored rest label of the recording).
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <tuple>

#include "algorithms/core/detection_metrics.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/study_factory.hpp"

namespace imubench::engine {

namespace {

/// The order statistics at the ascending `ranks` [r0, r1) of v[lo, hi), into out[r]: the middle rank
/// by one selection, then each side with its own ranks, O(n log q) for q ranks (a full sort costs
/// O(n log n), one selection per rank O(n q)). The values are those of a full sort.
void select_ranks(std::vector<double>& v, const std::vector<std::size_t>& ranks, std::size_t r0, std::size_t r1,
                  std::size_t lo, std::size_t hi, std::vector<double>& out) {
  if (r0 >= r1) return;
  const std::size_t mid = r0 + (r1 - r0) / 2, k = ranks[mid];
  std::nth_element(v.begin() + static_cast<std::ptrdiff_t>(lo), v.begin() + static_cast<std::ptrdiff_t>(k),
                   v.begin() + static_cast<std::ptrdiff_t>(hi));
  out[mid] = v[k];
  std::size_t a = mid, b = mid + 1;  // equal ranks share the value
  while (a > r0 && ranks[a - 1] == k) out[--a] = v[k];
  while (b < r1 && ranks[b] == k) out[b++] = v[k];
  select_ranks(v, ranks, r0, a, lo, k, out);
  select_ranks(v, ranks, b, r1, k + 1, hi, out);
}

/// The threshold refinement of docs/studies/detection.md#threshold-refinement-fsd-ltsd: from t0 (accuracy a0), t ± 2, then ± 1, then ± 0.5
/// dB about the running best, lower candidate first, a candidate kept only when strictly better. acc_at(t) evaluates one candidate. Returns
/// (threshold, accuracy).
template <class AccuracyAt>
std::pair<double, double> refine_db(double t0, double a0, AccuracyAt&& acc_at) {
  double t = t0, a = a0;
  for (const double step : {2.0, 1.0, 0.5}) {
    const double centre = t;
    for (const double c : {centre - step, centre + step}) {
      const double ac = acc_at(c);
      if (ac > a) t = c, a = ac;
    }
  }
  return {t, a};
}

class DetectionStudy final : public Study {
 public:
  DetectionStudy(const ExperimentConfig& cfg, const NeededRuns& needs) : cfg_(cfg) {
    for (const auto& [k, v] : cfg.metric_options) {
      const std::string key(k.str());
      if (key != "name" && key != "common_trials" && key != "quantiles" && key != "transfer_from" && key != "transfer_fs_hz" &&
          key != "agreement_rest")
        throw ConfigError(where(cfg.path, &v) + "metric." + key +
                          ": unknown key (allowed: name, common_trials, quantiles, transfer_from, transfer_fs_hz, agreement_rest)");
      if (key == "agreement_rest") {
        if (!v.is_string() || v.value<std::string>()->empty())
          throw ConfigError(where(cfg.path, &v) + "metric.agreement_rest: must name a per-sample channel of the dataset (1 = rest)");
        agreement_rest_ = *v.value<std::string>();
      } else if (key == "transfer_from") {
        if (!v.is_string()) throw ConfigError(where(cfg.path, &v) + "metric.transfer_from: must be the name of a detection config");
        transfer_from_ = *v.value<std::string>();
        const auto run = needs.find(transfer_from_);
        if (run == needs.end())
          throw ConfigError(where(cfg.path, &v) + "metric.transfer_from: '" + transfer_from_ +
                            "' must be one of the config's needs (needs = [\"" + transfer_from_ + "\"]): the run whose TAGP it transfers");
        transfer_run_ = run->second;
      } else if (key == "transfer_fs_hz") {
        if (!v.is_number() || !(*v.value<double>() > 0))
          throw ConfigError(where(cfg.path, &v) + "metric.transfer_fs_hz: must be a positive rate (Hz)");
        transfer_fs_ = *v.value<double>();
      } else if (key != "name" && (!v.is_integer() || *v.value<std::int64_t>() < 2)) {
        throw ConfigError(where(cfg.path, &v) + "metric." + key + ": must be an integer >= 2");
      }
    }
    if (!transfer_from_.empty() && !(transfer_fs_ > 0))
      throw ConfigError(cfg.metric_where + "metric.transfer_from needs metric.transfer_fs_hz (the synthetic rate)");
    if (const auto* n = cfg.metric_options.get("common_trials")) common_trials_ = static_cast<std::size_t>(*n->value<std::int64_t>());
    if (const auto* n = cfg.metric_options.get("quantiles")) quantiles_ = static_cast<std::size_t>(*n->value<std::int64_t>());
    metric_ = cfg.metric.empty() ? default_metric() : cfg.metric;
    if (metric_ != "accuracy")
      throw ConfigError(cfg.metric_where + "metric: the detection study optimises accuracy (got '" + metric_ + "')");
  }

  std::string default_metric() const override { return "accuracy"; }
  bool maximize(const std::string& m) const override { return m != "fpr"; }

  Family family() const override { return Family::detector; }

  std::vector<std::string> tagp_also() const override { return {"correlation"}; }

  std::vector<StudyStage> stages() override {
    return {{StudyStage::At::before_items, "common thresholds",
             [this](const Plan& plan, const std::filesystem::path&) { prepare(*plan.source, plan.cfg.algorithms); }}};
  }

  /// The transferred TAGPs and the common thresholds of every (algorithm, grid cell): a
  /// deterministic first pass every process and shard repeats.
  void prepare(const Source& source, const std::vector<AlgorithmEntry>& algos) {
    if (!transfer_from_.empty()) load_transfer(algos);
    thresholds_.assign(algos.size(), {});
    // Threshold-dependent entries: the coarse thresholds of each grid point's non-threshold cell.
    coarse_.assign(algos.size(), {});
    cell_of_.assign(algos.size(), {});
    for (std::size_t a = 0; a < algos.size(); ++a) {
      std::map<ParamSet, std::size_t> ids;
      cell_of_[a].assign(algos[a].grid_size(), SIZE_MAX);
      for (std::size_t g = 0; g < algos[a].grid_size(); ++g) {
        ParamSet key = algos[a].grid_point(g);
        const auto t = key.find("threshold");
        if (t == key.end() || !std::holds_alternative<double>(t->second)) continue;
        const double v = std::get<double>(t->second);
        key.erase(t);
        const auto [it, fresh] = ids.emplace(std::move(key), coarse_[a].size());
        if (fresh) coarse_[a].emplace_back();
        auto& list = coarse_[a][it->second];
        if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
        cell_of_[a][g] = it->second;
      }
    }
    const std::size_t n_first = std::min(common_trials_, source.trials());
    std::vector<SourceItem> items;
    for (std::size_t c = 0; c < source.cells(); ++c)
      for (std::size_t t = 0; t < n_first; ++t) items.push_back(source.load(c * source.trials() + t));
    if (!agreement_rest_.empty())
      for (const auto& it : items)
        if (agreement_reference(it) == nullptr)
          throw ConfigError(cfg_.metric_where + "metric.agreement_rest: recording '" + it.id + "' has no channel '" + agreement_rest_ +
                            "' with one value per sample");
    std::size_t samples = 0;
    for (const auto& it : items) samples += it.sets.front().size();
    kept_.assign(algos.size(), {});
    std::size_t kept_bytes = 0;
    for (std::size_t a = 0; a < algos.size(); ++a) {
      const auto& e = algos[a];
      thresholds_[a].resize(e.grid_size());
      std::vector<std::vector<double>> per_cell(e.grid_size());
      // These items' scores are kept for their own evaluation (a second pass would recompute them)
      // while they fit in the budget; kept or not, the values are the same.
      const bool keep = kept_bytes + e.grid_size() * samples * sizeof(double) <= kKeptScoreBytes;
      if (keep) {
        kept_bytes += e.grid_size() * samples * sizeof(double);
        kept_[a].assign(e.grid_size(), {});
      }
#pragma omp parallel for schedule(dynamic)
      for (std::size_t g = 0; g < e.grid_size(); ++g) {
        auto det = make_detector(e.name, e.grid_point(g));
        if (det->threshold_dependent()) {  // its own grid threshold is the common one (the counts hold one table)
          per_cell[g] = {det->threshold()};
          continue;
        }
        std::vector<double> pooled;
        for (const auto& it : items) {
          auto sc = det->score(it.sets.front());
          pooled.insert(pooled.end(), sc.begin(), sc.end());
          if (keep) kept_[a][g].emplace(it.item, std::move(sc));
        }
        std::vector<std::size_t> ranks;
        for (std::size_t q = 0; q < quantiles_ && !pooled.empty(); ++q) {
          const double p = static_cast<double>(q) / static_cast<double>(quantiles_ - 1);
          ranks.push_back(static_cast<std::size_t>(std::llround(p * static_cast<double>(pooled.size() - 1))));
        }
        std::vector<double> th(ranks.size());
        select_ranks(pooled, ranks, 0, ranks.size(), 0, pooled.size(), th);
        th.erase(std::unique(th.begin(), th.end()), th.end());
        per_cell[g] = std::move(th);
      }
      thresholds_[a] = std::move(per_cell);
    }
  }

  const std::vector<double>& common_thresholds(std::size_t a, std::size_t g) const override { return thresholds_.at(a).at(g); }

  bool compact_grid_rows() const override { return true; }

  /// Transfer (docs/studies/detection.md#transfer-of-the-synthetic-optimum): the synthetic run's TAGP of the same label, windows and hops
  /// scaled by fs_real / fs_synth (rounded, >= 2 / >= 1), thresholds as the detector scales them with its window
  /// (MotionDetector::window_scaled_threshold: the scores that grow with the window).
  std::vector<ExtraEvaluation> extra_evaluations(const SourceItem& item, std::size_t, const AlgorithmEntry& e) const override {
    if (transfer_from_.empty()) return {};
    ExtraEvaluation x;
    x.stage = "transfer";
    const auto it = transfer_.find(e.label);
    const ImuSeries& s = item.sets.front();
    if (it == transfer_.end()) {
      x.ev.status = Status::failed("no_transfer", "no TAGP for '" + e.label + "' in " + transfer_from_);
      return {x};
    }
    if (!s.truth || s.truth->active.size() != s.size()) {
      x.ev.status = Status::failed("no_truth", "the source has no activity reference (truth.active)");
      return {x};
    }
    const double ratio = s.fs_hz / transfer_fs_;
    ParamSet ps = e.fixed, shown;
    double w_ratio = 1.0;
    for (const auto& [k, v] : it->second) {
      if (k == "window" || k == "hop") {
        const auto scaled = std::max<std::int64_t>(k == "window" ? 2 : 1, std::llround(v * ratio));
        ps[k] = scaled;
        if (k == "window") w_ratio = static_cast<double>(scaled) / v;
      } else {
        ps[k] = v;
      }
    }
    if (ps.count("hop") && ps.count("window"))
      ps["hop"] = std::min(std::get<std::int64_t>(ps["hop"]), std::get<std::int64_t>(ps["window"]));
    auto show = [&] {
      for (const auto& k : {"window", "hop", "threshold", "hp_hz", "lp_hz", "lambda"})
        if (ps.count(k)) shown[k] = ps[k];
      x.params = shown;
    };
    show();
    try {
      if (ps.count("threshold")) {
        ps["threshold"] = make_detector(e.name, ps)->window_scaled_threshold(w_ratio);
        show();
      }
      const auto det = make_detector(e.name, ps);
      const auto& ref = s.truth->active;
      const double th = det->threshold();
      const Confusion c = det->threshold_dependent() ? det->prepare(s)->sweep(ref, {th}).front()
                                                      : RankedScore(det->score(s), ref).counts({th}).front();
      const DetectionMetrics r = detection_metrics(c);
      x.ev.metrics = {{"accuracy", r.accuracy}, {"correlation", r.correlation}, {"threshold", th}};
    } catch (const std::exception& ex) {
      x.ev.status = Status::failed("transfer", ex.what());
    }
    return {x};
  }

  /// The TAGP threshold of a threshold-dependent detector refined like a (signal, cell)'s
  /// (docs/studies/detection.md#threshold-refinement-fsd-ltsd):
  /// ±2, ±1, ±0.5 dB about the running best of the mean accuracy over the items. Every candidate the
  /// search can visit is a multiple of 0.5 dB within ±3.5 dB, so one pass over the items evaluates
  /// all fifteen (one spectra computation per item) and the search runs on the pooled counts.
  std::optional<RefinedPoint> refine_global(const Source& source, std::size_t a, const AlgorithmEntry& e, const ParamSet& point,
                                            const std::vector<std::size_t>& all, const std::vector<std::size_t>& tune,
                                            const std::vector<std::size_t>& score) const override {
    if (tune.empty()) return std::nullopt;
    const Lattice* lat = lattice(source, a, e, point, all);
    if (lat == nullptr) return std::nullopt;
    // Candidate t sits at index 7 + 2 (t - t0) of the half-dB lattice; every search step lands on it.
    const auto index = [&](double t) { return static_cast<std::size_t>(std::lround(7.0 + 2.0 * (t - lat->t0))); };
    const auto mean_accuracy = [&](double t) {
      double sum = 0.0;
      for (std::size_t id : tune) sum += accuracy(lat->counts.at(id)[index(t)]);
      return sum / static_cast<double>(tune.size());
    };
    const double t = refine_db(lat->t0, mean_accuracy(lat->t0), mean_accuracy).first;
    RefinedPoint rp;
    rp.params = point;
    rp.params["threshold"] = t;
    for (std::size_t id : score) {
      const DetectionMetrics r = detection_metrics(lat->counts.at(id)[index(t)]);
      rp.metrics.push_back({{"accuracy", r.accuracy}, {"correlation", r.correlation}});
    }
    return rp;
  }

  Evaluation evaluate(const SourceItem& item, std::size_t a, const AlgorithmEntry& e, const ParamSet& params) const override {
    Evaluation ev;
    const ImuSeries& s = item.sets.front();
    if (!s.truth || s.truth->active.size() != s.size()) {
      ev.status = Status::failed("no_truth", "the source has no activity reference (truth.active)");
      return ev;
    }
    const auto& ref = s.truth->active;
    const std::vector<std::uint8_t>* alt = agreement_rest_.empty() ? nullptr : agreement_reference(item);
    if (!agreement_rest_.empty() && alt == nullptr) {
      ev.status = Status::failed("no_channel", "recording '" + item.id + "' has no channel '" + agreement_rest_ + "'");
      return ev;
    }
    auto det = make_detector(e.name, params);
    Confusion best;
    double th = det->threshold(), area = NAN, agree = NAN;
    if (det->threshold_dependent()) {  // fsd/ltsd: the threshold is a grid parameter (the fastest axis)
      const std::size_t g = index_of(e, params);
      const std::size_t cell = g == SIZE_MAX ? SIZE_MAX : cell_of_.at(a).at(g);
      static const std::vector<double> own_only;
      const CellSweep& cs = cell_sweep(item, a, params, cell == SIZE_MAX ? own_only : coarse_[a][cell], *det, alt);
      const auto k = static_cast<std::size_t>(std::find(cs.coarse.begin(), cs.coarse.end(), th) - cs.coarse.begin());
      best = cs.counts.at(k);
      ev.counts = {best};  // the common threshold of this grid point is its own threshold
      if (k ==
          cs.best) {  // the cell's coarse optimum carries the refined optimum (docs/studies/detection.md#threshold-refinement-fsd-ltsd)
        th = cs.refined_threshold;
        best = cs.refined;
        agree = cs.refined_agreement;  // (the other coarse points are never a per-signal optimum)
      }
    } else {  // exact per-signal optimum over every cut, and the counts at the common thresholds
      const std::size_t g = index_of(e, params);
      const std::vector<double> score = take_kept(a, g, item.item, [&] { return det->score(s); });
      const RankedScore ranked(score, ref);
      const BestThreshold b = ranked.best();
      th = b.threshold;
      best = b.counts;
      area = ranked.auc();
      if (alt != nullptr) agree = agreement(score, th, *alt);
      static const std::vector<double> none;
      ev.counts = ranked.counts(g == SIZE_MAX ? none : thresholds_.at(a).at(g));
    }
    const DetectionMetrics r = detection_metrics(best);
    ev.metrics = {{"accuracy", r.accuracy}, {"correlation", r.correlation}, {"threshold", th}, {"tpr", r.tpr},
                  {"fpr", r.fpr},           {"f1", r.f1},                   {"auc", area}};
    if (alt != nullptr) ev.metrics.push_back({"agreement", agree});
    return ev;
  }

 private:
  /// The grid index of `params` (the runner visits the grid in order, so the search starts after
  /// the previous hit and is O(1) amortised).
  static std::size_t index_of(const AlgorithmEntry& e, const ParamSet& params) {
    thread_local std::size_t hint = 0;
    const std::size_t n = e.grid_size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t g = (hint + k) % n;
      if (e.grid_point(g) == params) {
        hint = g + 1;
        return g;
      }
    }
    return SIZE_MAX;
  }

  /// The score prepare() kept for (algorithm, grid cell, item), moved out (each is evaluated once,
  /// by the one thread that runs the item, so the map itself is never modified concurrently), or
  /// `compute()` when none was kept.
  template <class F>
  std::vector<double> take_kept(std::size_t a, std::size_t g, std::size_t item, F&& compute) const {
    if (g != SIZE_MAX && a < kept_.size() && !kept_[a].empty()) {
      const auto it = kept_[a][g].find(item);
      if (it != kept_[a][g].end() && !it->second.empty()) return std::move(it->second);
    }
    return compute();
  }

  /// The second marker of metric.agreement_rest for an item (active = 1 − the rest channel), built
  /// once per item; nullptr when the recording has no such channel of the series' length.
  const std::vector<std::uint8_t>* agreement_reference(const SourceItem& item) const {
    const std::string key = "agreement_rest:" + agreement_rest_;
    if (const auto it = item.cached.find(key); it != item.cached.end())
      return static_cast<const std::vector<std::uint8_t>*>(it->second.get());
    const auto ch = item.channels.find(agreement_rest_);
    if (ch == item.channels.end() || ch->second.size() != item.sets.front().size()) return nullptr;
    auto active = std::make_shared<std::vector<std::uint8_t>>(ch->second.size());
    for (std::size_t k = 0; k < active->size(); ++k) (*active)[k] = ch->second[k] < 0.5 ? 1 : 0;
    item.cached[key] = active;
    return active.get();
  }

  /// The fraction of samples where the marker (score > threshold) equals `active`.
  static double agreement(const std::vector<double>& score, double threshold, const std::vector<std::uint8_t>& active) {
    std::size_t same = 0;
    for (std::size_t k = 0; k < score.size(); ++k) same += (score[k] > threshold) == (active[k] != 0);
    return score.empty() ? NAN : static_cast<double>(same) / static_cast<double>(score.size());
  }

  /// One (signal, non-threshold cell) of a threshold-dependent detector: counts at the cell's coarse
  /// thresholds (its grid points), and the ±2, ±1, ±0.5 dB refinement about the running best (with
  /// its agreement with the second marker when there is one).
  struct CellSweep {
    std::vector<double> coarse;
    std::vector<Confusion> counts;
    std::size_t best = 0;
    double refined_threshold = 0.0;
    Confusion refined;
    double refined_agreement = NAN;
  };

  /// Kept per thread across the consecutive grid points that differ only in the threshold: the
  /// detector's spectra are computed once per (signal, cell), one gated recursion per threshold.
  static const CellSweep& cell_sweep(const SourceItem& item, std::size_t a, const ParamSet& params, const std::vector<double>& coarse,
                                     const MotionDetector& det, const std::vector<std::uint8_t>* alt) {
    struct Slot {
      const ImuSeries* series = nullptr;
      std::string id;
      std::uint64_t seed = 0;
      std::size_t algorithm = SIZE_MAX;
      ParamSet key;
      CellSweep sweep;
    };
    thread_local Slot slot;
    ParamSet key = params;
    key.erase("threshold");
    const ImuSeries& s = item.sets.front();
    if (slot.series == &s && slot.id == item.id && slot.seed == item.data_seed && slot.algorithm == a && slot.key == key)
      return slot.sweep;
    CellSweep cs;
    cs.coarse = coarse;
    if (cs.coarse.empty()) cs.coarse.push_back(det.threshold());
    const auto cache = det.prepare(s);
    const auto& ref = s.truth->active;
    cs.counts = cache->sweep(ref, cs.coarse);
    // Running best: the highest accuracy, ties to the lower threshold.
    for (std::size_t k = 1; k < cs.coarse.size(); ++k) {
      const double ak = accuracy(cs.counts[k]), ab = accuracy(cs.counts[cs.best]);
      if (ak > ab || (ak == ab && cs.coarse[k] < cs.coarse[cs.best])) cs.best = k;
    }
    std::map<double, Confusion> tried{{cs.coarse[cs.best], cs.counts[cs.best]}};
    const auto at = [&](double t) { return accuracy(tried.emplace(t, cache->sweep(ref, {t}).front()).first->second); };
    cs.refined_threshold = refine_db(cs.coarse[cs.best], accuracy(cs.counts[cs.best]), at).first;
    cs.refined = tried.at(cs.refined_threshold);
    if (alt != nullptr) cs.refined_agreement = accuracy(cache->sweep(*alt, {cs.refined_threshold}).front());
    slot.series = &s;
    slot.id = item.id;
    slot.seed = item.data_seed;
    slot.algorithm = a;
    slot.key = std::move(key);
    slot.sweep = std::move(cs);
    return slot.sweep;
  }

  /// The TAGP parameters per label from the needed synthetic run's summary.csv.
  void load_transfer(const std::vector<AlgorithmEntry>& algos) {
    const CsvTable t = read_csv_file((transfer_run_ / "summary.csv").string());
    const int c_label = t.column("label"), c_stat = t.column("stat"), c_q = t.column("quantity"), c_mean = t.column("mean");
    for (const auto& row : t.rows)
      if (row[c_stat] == "tagp" && row[c_q].rfind("param:", 0) == 0) transfer_[row[c_label]][row[c_q].substr(6)] = std::stod(row[c_mean]);
    (void)algos;
  }

  const ExperimentConfig& cfg_;
  std::string agreement_rest_;  ///< metric.agreement_rest: the rest channel of the second marker (empty: none)
  std::string transfer_from_;
  std::filesystem::path transfer_run_;  // its run folder (a finished run: plan.cpp checks)
  double transfer_fs_ = 0.0;
  std::map<std::string, std::map<std::string, double>> transfer_;  // label -> TAGP parameter -> value
  std::string metric_;
  std::size_t common_trials_ = 20, quantiles_ = 201;
  std::vector<std::vector<std::vector<double>>> thresholds_;  // [algorithm][grid cell]
  std::vector<std::vector<std::vector<double>>> coarse_;      // [algorithm][threshold cell] -> its grid thresholds
  std::vector<std::vector<std::size_t>> cell_of_;             // [algorithm][grid cell] -> threshold cell
  // [algorithm][grid cell] -> item -> score, kept by prepare() for the first items (empty per
  // algorithm when over the budget); the item-level entries are moved out by evaluate().
  static constexpr std::size_t kKeptScoreBytes = std::size_t{1} << 30;
  mutable std::vector<std::vector<std::map<std::size_t, std::vector<double>>>> kept_;

  /// Counts of every item of a row at the 15 half-dB thresholds t0 - 3.5 ... t0 + 3.5 about a grid
  /// point's threshold t0 (the reach of the ±2, ±1, ±0.5 search): one pass per point, shared by the
  /// TAGP and the held-out folds that choose the same point.
  struct Lattice {
    double t0 = 0.0;
    std::map<std::size_t, std::vector<Confusion>> counts;
  };
  const Lattice* lattice(const Source& source, std::size_t a, const AlgorithmEntry& e, const ParamSet& point,
                         const std::vector<std::size_t>& items) const {
    std::lock_guard<std::mutex> lock(lattice_mutex_);
    // Keyed by the items too: each source cell (a [[sweep]] level) has its own signals, and a table
    // over a subset of the recordings asks for fewer items.
    const auto key = std::make_tuple(a, point, items);
    if (auto it = lattices_.find(key); it != lattices_.end()) return it->second ? &*it->second : nullptr;
    std::optional<Lattice>& slot = lattices_[key];
    const auto det = make_detector(e.name, point);
    if (!det->threshold_dependent() || items.empty()) return nullptr;
    Lattice lat;
    lat.t0 = det->threshold();
    std::vector<double> cand;
    for (int k = -7; k <= 7; ++k) cand.push_back(lat.t0 + 0.5 * k);
    // The items are loaded (synthesised) once for every lattice of the summary.
    std::vector<std::size_t> missing;
    for (std::size_t id : items)
      if (!loaded_.count(id)) missing.push_back(id);
    std::vector<SourceItem> fresh(missing.size());
#pragma omp parallel for schedule(dynamic)
    for (std::size_t k = 0; k < missing.size(); ++k) fresh[k] = source.load(missing[k]);
    for (std::size_t k = 0; k < missing.size(); ++k) loaded_.emplace(missing[k], std::move(fresh[k]));
    std::vector<std::vector<Confusion>> counts(items.size());
    bool ok = true;
#pragma omp parallel for schedule(dynamic)
    for (std::size_t i = 0; i < items.size(); ++i) {
      const ImuSeries& s = loaded_.at(items[i]).sets.front();
      if (!s.truth || s.truth->active.size() != s.size()) {
#pragma omp atomic write
        ok = false;
        continue;
      }
      counts[i] = det->prepare(s)->sweep(s.truth->active, cand);
    }
    if (!ok) return nullptr;
    for (std::size_t i = 0; i < items.size(); ++i) lat.counts[items[i]] = std::move(counts[i]);
    slot = std::move(lat);
    return &*slot;
  }
  mutable std::mutex lattice_mutex_;
  mutable std::map<std::tuple<std::size_t, ParamSet, std::vector<std::size_t>>, std::optional<Lattice>> lattices_;
  mutable std::map<std::size_t, SourceItem> loaded_;
};

}  // namespace

std::unique_ptr<Study> make_detection_study(const ExperimentConfig& cfg, const NeededRuns& needs) {
  return std::make_unique<DetectionStudy>(cfg, needs);
}

}  // namespace imubench::engine
