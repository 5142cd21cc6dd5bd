#include "experiments/engine/execute.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "algorithms/core/param_lanes.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/lane_batches.hpp"
#include "experiments/engine/tuners.hpp"

namespace imubench::engine {

std::string params_text(const ParamSet& ps) {
  std::string s;
  for (const auto& [k, v] : ps) s += (s.empty() ? "" : ";") + k + "=" + param_value_str(v);
  return s;
}

namespace {

/// Each row's tuned optimum on this item (empty when it failed or did not run), for the rows whose
/// `start` reads it; filled in config order, so only earlier rows are ever read.
using TunedOptima = std::vector<std::optional<std::vector<double>>>;

class ItemRunner {
 public:
  ItemRunner(const Plan& plan, const SourceItem& item) : plan_(plan), item_(item), tuned_(plan.cfg.algorithms.size()) {}

  void run_entry(std::size_t a) {
    const AlgorithmEntry& e = plan_.cfg.algorithms[a];
    const std::size_t best = run_grid(a, e);
    for (const auto& x : plan_.study->extra_evaluations(item_, a, e)) append_rows(e, x.stage.c_str(), 0, x.params, x.ev);
    if (e.tuner != "grid") run_tuner_row(a, e, best);
  }

  ItemOutput out;

 private:
  /// The rows of one evaluation.
  void append_rows(const AlgorithmEntry& e, const char* stage, std::size_t grid_cell, const ParamSet& ps, const Evaluation& ev) {
    const std::string status = ev.status.str();
    const std::vector<MetricValue> failed{{plan_.metric, NAN}};
    for (const auto& m : ev.metrics.empty() ? failed : ev.metrics)
      out.rows += csv_line({std::to_string(item_.item), std::to_string(item_.cell), plan_.cfg.cells[item_.cell].label,
                            std::to_string(item_.trial), item_.id, std::to_string(item_.data_seed), e.name, e.label, stage,
                            std::to_string(grid_cell), params_text(ps), m.name, fmt_num(ev.status.is_failed() ? NAN : m.value), status});
  }

  Evaluation evaluate(std::size_t a, const AlgorithmEntry& e, const ParamSet& ps) const {
    try {
      return plan_.study->evaluate(item_, a, e, ps);
    } catch (const std::exception& ex) {
      Evaluation ev;
      ev.status = Status::failed("exception", ex.what());
      return ev;
    }
  }

  /// A lane batch's evaluations; when the batch throws (a parameter set the filter refuses, say),
  /// each point on its own, so that every point gets the status evaluate() gives it.
  std::vector<Evaluation> evaluate_lanes(std::size_t a, const AlgorithmEntry& e, const std::vector<ParamSet>& ps) const {
    try {
      std::vector<Evaluation> evs = plan_.study->evaluate_lanes(item_, a, e, ps);
      if (evs.size() == ps.size()) return evs;
    } catch (const std::exception&) {
    }
    std::vector<Evaluation> evs;
    for (const ParamSet& p : ps) evs.push_back(evaluate(a, e, p));
    return evs;
  }

  static const std::vector<std::string>& lane_params(const AlgorithmEntry& e) {
    static const std::vector<std::string> none;
    const AlgorithmInfo* info = find_algorithm(e.name);
    return info != nullptr ? info->descriptor.lane_params : none;
  }

  /// Groups the entry's grid points into lane batches when its algorithm has parameter lanes.
  void plan_lanes(const AlgorithmEntry& e) {
    batches_.clear(), batch_of_.clear(), pending_.clear();
    if (lane_params(e).empty()) return;
    batches_ = lane_batches(e.points, lane_params(e), kParamLanes);
    batch_of_.resize(e.grid_size());
    for (std::size_t b = 0; b < batches_.size(); ++b)
      for (std::size_t g : batches_[b]) batch_of_[g] = b;
    pending_.resize(e.grid_size());
  }

  /// The evaluations of `ps`, in order, in lane batches (the tuners' several points at once).
  std::vector<Evaluation> evaluate_batched(std::size_t a, const AlgorithmEntry& e, const std::vector<ParamSet>& ps) const {
    std::vector<Evaluation> out(ps.size());
    for (const std::vector<std::size_t>& batch : lane_batches(ps, lane_params(e), kParamLanes)) {
      std::vector<ParamSet> b;
      for (std::size_t i : batch) b.push_back(ps[i]);
      std::vector<Evaluation> evs = evaluate_lanes(a, e, b);
      for (std::size_t k = 0; k < batch.size(); ++k) out[batch[k]] = std::move(evs[k]);
    }
    return out;
  }

  /// Grid point g's evaluation: its lane batch runs when its first point is asked for; the others
  /// wait in pending_ until the grid loop reaches them, so rows keep the grid order.
  Evaluation grid_evaluation(std::size_t a, const AlgorithmEntry& e, std::size_t g) {
    if (batch_of_.empty()) return evaluate(a, e, e.grid_point(g));
    if (!pending_[g]) {
      const std::vector<std::size_t>& batch = batches_[batch_of_[g]];
      std::vector<ParamSet> ps;
      for (std::size_t i : batch) ps.push_back(e.grid_point(i));
      std::vector<Evaluation> evs = evaluate_lanes(a, e, ps);
      for (std::size_t k = 0; k < batch.size(); ++k) pending_[batch[k]] = std::move(evs[k]);
    }
    Evaluation ev = std::move(*pending_[g]);
    pending_[g].reset();
    return ev;
  }

  double headline(const Evaluation& ev) const { return ev.status.is_failed() ? NAN : ev.value(plan_.metric); }

  bool better(double v, double best) const { return std::isfinite(v) && (!std::isfinite(best) || (plan_.maximize ? v > best : v < best)); }

  /// Every grid point (a compact study keeps only the best point's rows); returns the best cell and
  /// keeps each point's headline value (tuner long_l continues the grid).
  std::size_t run_grid(std::size_t a, const AlgorithmEntry& e) {
    std::size_t best = 0;
    double best_v = NAN;
    const bool compact = plan_.study->compact_grid_rows();
    Evaluation best_ev;
    grid_v_.assign(e.grid_size(), NAN);
    plan_lanes(e);
    for (std::size_t g = 0; g < e.grid_size(); ++g) {
      const ParamSet ps = e.grid_point(g);
      Evaluation ev = grid_evaluation(a, e, g);
      if (!compact) append_rows(e, "grid", g, ps, ev);
      const double v = headline(ev);
      grid_v_[g] = v;
      const auto n = static_cast<std::uint32_t>(ev.counts.size());
      out.counts.append(reinterpret_cast<const char*>(&n), sizeof n);
      out.counts.append(reinterpret_cast<const char*>(ev.counts.data()), ev.counts.size() * sizeof(Confusion));
      const bool is_better = better(v, best_v);
      if (is_better) {
        best_v = v;
        best = g;
      }
      if (compact && (is_better || g == 0)) {
        ev.counts.clear();
        best_ev = std::move(ev);
      }
    }
    if (compact && e.grid_size() > 0) append_rows(e, "grid", best, e.grid_point(best), best_ev);
    return best;
  }

  /// Overrides the parameters of `start` named in the entry's `start` key with the earlier rows'
  /// tuned optima on this item; a failed status when such a row has no optimum or a tuned
  /// coordinate's value lies outside this entry's bounds (the value is set either way, so the row's
  /// params show it; an unconstrained tuner has none).
  Status apply_tuned_starts(const AlgorithmEntry& e, ParamSet& start) const {
    for (const TunedStart& s : e.start) {
      const AlgorithmEntry& from = plan_.cfg.algorithms[s.row];
      const std::string& name = s.name;
      if (!tuned_[s.row])
        return Status::failed("start_row_failed", fmt::format("{}: row '{}' has no tuned optimum on this item", name, from.label));
      const double x = (*tuned_[s.row])[s.row_param];
      start[name] = x;
      if (!s.tuned || tuner_is_unconstrained(e.tuner)) continue;
      const auto [lo, hi] = e.bounds[s.param];
      if (!(x >= lo && x <= hi))
        return Status::failed("start_out_of_bounds", fmt::format("{} = {} from row '{}' is outside [{}, {}]", name, x, from.label, lo, hi));
    }
    return {};
  }

  /// Continuous tuning from the best grid point, within the entry's bounds, scales in log10
  /// (plan.spaces); `start` overrides some coordinates with an earlier row's tuned optimum.
  void run_tuner_row(std::size_t a, const AlgorithmEntry& e, std::size_t best) {
    const TunerSpace& space = plan_.spaces[a];
    ParamSet start = e.grid_point(best);
    if (const Status st = apply_tuned_starts(e, start); st.is_failed()) {
      Evaluation ev;
      ev.status = st;
      append_rows(e, "tuned", best, start, ev);
      return;
    }
    TuneProblem p;
    for (std::size_t k = 0; k < e.tune.size(); ++k) {  // a start point's value, else the fallback
      double x0 = space.fallback_start[k];
      if (const auto it = start.find(e.tune[k]); it != start.end()) {
        if (const auto* d = std::get_if<double>(&it->second))
          x0 = *d;
        else if (const auto* i = std::get_if<std::int64_t>(&it->second))
          x0 = static_cast<double>(*i);
        else
          x0 = 0.5 * (e.bounds[k].first + e.bounds[k].second);
      }
      p.x0.push_back(x0);
      p.lo.push_back(e.bounds[k].first);
      p.hi.push_back(e.bounds[k].second);
    }
    p.log10 = space.log10;
    p.max_evaluations = e.max_evaluations;
    p.xtol_rel = e.xtol;
    p.long_l = e.long_l;
    p.long_l_steps = e.long_l_steps;
    auto to_params = [&](const std::vector<double>& x) {
      ParamSet ps = start;
      for (std::size_t k = 0; k < x.size(); ++k) {
        if (space.integer[k])
          ps[e.tune[k]] = static_cast<std::int64_t>(std::llround(x[k]));
        else
          ps[e.tune[k]] = x[k];
      }
      return ps;
    };
    const double sign = plan_.maximize ? -1.0 : 1.0;
    p.objective = [&](const std::vector<double>& x) {
      const double v = headline(evaluate(a, e, to_params(x)));
      return std::isfinite(v) ? sign * v : 1e300;
    };
    p.residuals = [&](const std::vector<double>& x) { return evaluate(a, e, to_params(x)).residuals; };
    if (!batches_.empty())  // the entry has parameter lanes
      p.objectives = [&](const std::vector<std::vector<double>>& xs) {
        std::vector<ParamSet> ps;
        for (const auto& x : xs) ps.push_back(to_params(x));
        std::vector<double> f;
        for (const Evaluation& ev : evaluate_batched(a, e, ps)) {
          const double v = headline(ev);
          f.push_back(std::isfinite(v) ? sign * v : 1e300);
        }
        return f;
      };
    if (e.tuner == "long_l") long_l_grid(e, sign, p);
    TuneResult r;
    Evaluation ev;
    try {
      r = run_tuner(e.tuner, p);
      ev = evaluate(a, e, to_params(r.x));
      if (!r.converged && !ev.status.is_failed()) ev.status = Status::warning("no_convergence", r.message);
    } catch (const std::exception& ex) {
      ev.status = Status::failed("tuner", ex.what());
      r.x = p.x0;
    }
    if (!ev.status.is_failed()) tuned_[a] = r.x;
    append_rows(e, "tuned", best, to_params(r.x), ev);
  }

  /// Tuner long_l continues the grid: each grid point's tuned coordinates and (signed) value.
  void long_l_grid(const AlgorithmEntry& e, double sign, TuneProblem& p) const {
    for (std::size_t g = 0; g < e.grid_size(); ++g) {
      std::vector<double> x(e.tune.size(), NAN);
      for (std::size_t k = 0; k < e.tune.size(); ++k)
        if (const auto i = e.grid_point(g).find(e.tune[k]); i != e.grid_point(g).end()) {
          if (const auto* d = std::get_if<double>(&i->second))
            x[k] = *d;
          else if (const auto* n = std::get_if<std::int64_t>(&i->second))
            x[k] = static_cast<double>(*n);
        }
      p.grid_x.push_back(std::move(x));
      p.grid_f.push_back(std::isfinite(grid_v_[g]) ? sign * grid_v_[g] : 1e300);
    }
  }

  const Plan& plan_;
  const SourceItem& item_;
  TunedOptima tuned_;
  std::vector<double> grid_v_;                      // the current entry's grid values
  std::vector<std::vector<std::size_t>> batches_;   // the current entry's lane batches (none: no lanes)
  std::vector<std::size_t> batch_of_;               // grid point -> its batch
  std::vector<std::optional<Evaluation>> pending_;  // evaluated with an earlier point of their batch
};

}  // namespace

const std::vector<std::string>& trials_header() {
  static const std::vector<std::string> h{"item",  "cell",  "cell_label", "trial",  "recording", "data_seed", "algorithm",
                                          "label", "stage", "grid_cell",  "params", "metric",    "value",     "status"};
  return h;
}

ItemOutput run_item(const Plan& plan, const SourceItem& item, std::vector<double>& seconds, std::size_t first_entry) {
  ItemRunner runner(plan, item);
  for (std::size_t a = first_entry; a < plan.cfg.algorithms.size(); ++a) {
    const AlgorithmEntry& e = plan.cfg.algorithms[a];
    if (!e.cells.empty() && std::find(e.cells.begin(), e.cells.end(), item.cell) == e.cells.end()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    runner.run_entry(a);
    seconds[a] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return std::move(runner.out);
}

}  // namespace imubench::engine
