#include "experiments/engine/summary.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>

#include "algorithms/core/detection_metrics.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/execute.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/run_folder.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

struct Point {  // one evaluated parameter set of one item
  std::string params;
  std::map<std::string, double> metrics;
  bool failed = false;
};

struct ItemResult {
  std::size_t item = 0;
  std::vector<Point> grid;       // by grid cell
  std::optional<Point> tuned;
  std::optional<Point> transfer;  // detection: the synthetic TAGP applied to this item
  std::vector<std::vector<Confusion>> counts;  // by grid cell
};

std::map<std::string, double> numeric_params(const std::string& text, const AlgorithmEntry& e) {
  std::set<std::string> varied(e.tune.begin(), e.tune.end());
  for (const auto& a : e.grid) varied.insert(a.param);
  std::map<std::string, double> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto semi = text.find(';', pos);
    const std::string kv = text.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos);
    const auto eq = kv.find('=');
    if (eq != std::string::npos && varied.count(kv.substr(0, eq))) {
      const ParamValue v = parse_param_text(kv.substr(eq + 1));
      if (const auto* d = std::get_if<double>(&v)) out[kv.substr(0, eq)] = *d;
      else if (const auto* i = std::get_if<std::int64_t>(&v)) out[kv.substr(0, eq)] = static_cast<double>(*i);
    }
    if (semi == std::string::npos) break;
    pos = semi + 1;
  }
  return out;
}

Stat stat_of(const std::vector<double>& xs) {
  Stat s;
  std::vector<double> v;
  for (double x : xs)
    if (std::isfinite(x)) v.push_back(x);
  s.n = v.size();
  s.n_failed = xs.size() - v.size();
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  } else {
    s.sd = 0.0;
  }
  return s;
}

class Summariser {
 public:
  Summariser(const Plan& plan, std::size_t a, std::size_t cell, std::vector<ItemResult> items, bool refine, bool global)
      : cfg_(plan.cfg),
        metric_(plan.metric),
        study_(*plan.study),
        a_(a),
        e_(plan.cfg.algorithms[a]),
        cell_(cell),
        items_(std::move(items)),
        max_(plan.maximize),
        source_(*plan.source),
        refine_(refine),
        global_(global) {}

  bool better(double v, double best) const { return std::isfinite(v) && (!std::isfinite(best) || (max_ ? v > best : v < best)); }

  const Point* optimum(const ItemResult& r) const {
    if (r.tuned) return &*r.tuned;
    const Point* best = nullptr;
    double bv = NAN;
    for (const auto& p : r.grid) {
      const auto m = p.metrics.find(metric_);  // compact trials.csv: only the best cell has rows
      const double v = p.failed || m == p.metrics.end() ? NAN : m->second;
      if (better(v, bv)) { bv = v; best = &p; }
    }
    return best;
  }

  /// A global parameter point: grid cell g, and for detection the common-threshold index j (or -1).
  struct Global {
    std::size_t g = 0;
    long j = -1;
  };

  bool use_counts() const {
    for (const auto& r : items_)
      for (const auto& c : r.counts)
        if (!c.empty()) return true;
    return false;
  }

  double value_at(const ItemResult& r, const Global& gp, const std::string& metric) const {
    if (gp.j >= 0) {
      const auto& c = r.counts[gp.g];
      if (static_cast<std::size_t>(gp.j) >= c.size()) return NAN;
      const Confusion& k = c[static_cast<std::size_t>(gp.j)];
      if (metric == "accuracy") return accuracy(k);
      if (metric == "correlation") return correlation(k);
      return NAN;
    }
    const Point& p = r.grid[gp.g];
    if (p.failed) return NAN;
    const auto it = p.metrics.find(metric);
    return it == p.metrics.end() ? NAN : it->second;
  }

  Global choose(const std::vector<const ItemResult*>& subset) const {
    Global best;
    double bv = NAN;
    const std::size_t G = e_.grid_size();
    const bool counts = use_counts();
    for (std::size_t g = 0; g < G; ++g) {
      const std::size_t J = counts ? study_.common_thresholds(a_, g).size() : 1;
      // Item-major over each cell's contiguous counts; per (g, j) the sum runs over the items in order.
      std::vector<double> sum(J, 0.0);
      std::vector<std::uint8_t> ok(J, 1);
      for (const auto* r : subset)
        for (std::size_t j = 0; j < J; ++j) {
          const double v = value_at(*r, Global{g, counts ? static_cast<long>(j) : -1}, metric_);
          if (!std::isfinite(v)) ok[j] = 0;  // a cell that fails on a signal is never global
          sum[j] += v;
        }
      for (std::size_t j = 0; j < J; ++j) {
        const double mean = subset.empty() ? NAN : sum[j] / static_cast<double>(subset.size());
        if (ok[j] != 0 && better(mean, bv)) {
          bv = mean;
          best = {g, counts ? static_cast<long>(j) : -1};
        }
      }
    }
    return best;
  }

  std::map<std::string, double> params_of(const Global& gp) const {
    auto out = numeric_params(params_text(e_.grid_point(gp.g)), e_);
    if (gp.j >= 0) out["threshold"] = study_.common_thresholds(a_, gp.g)[static_cast<std::size_t>(gp.j)];
    return out;
  }

  RowSummary run() const {
    RowSummary s;
    s.label = e_.label;
    s.algorithm = e_.name;
    s.key = e_.key;
    s.reference_key = e_.reference_key;
    s.cell = cell_;
    s.cell_label = cfg_.cells[cell_].label;
    s.tuner = e_.tuner;
    s.n_trials = items_.size();
    // per-trial optimum
    std::vector<std::string> metric_names{metric_};
    std::map<std::string, std::vector<double>> vals;
    std::vector<std::string> param_names;
    for (const auto& r : items_) {
      const Point* p = optimum(r);
      if (p == nullptr) {
        vals[metric_].push_back(NAN);
        s.optimum_by_item[r.item] = NAN;
        continue;
      }
      const auto head = p->metrics.find(metric_);
      s.optimum_by_item[r.item] = p->failed || head == p->metrics.end() ? NAN : head->second;
      for (const auto& [m, v] : p->metrics) {
        if (std::find(metric_names.begin(), metric_names.end(), m) == metric_names.end()) metric_names.push_back(m);
        vals[m].push_back(v);
        if (m != metric_) s.metric_by_item[m][r.item] = p->failed ? NAN : v;
      }
      for (auto [k, v] : numeric_params(p->params, e_)) {
        if (std::find(param_names.begin(), param_names.end(), k) == param_names.end()) param_names.push_back(k);
        // A metric named like a grid parameter is the value finally used (the refined fsd/ltsd threshold).
        if (const auto m = p->metrics.find(k); m != p->metrics.end() && std::isfinite(m->second)) v = m->second;
        vals["param:" + k].push_back(v);
      }
    }
    for (const auto& m : metric_names) s.optimum.push_back({m, stat_of(vals[m])});
    for (const auto& k : param_names) s.optimum.push_back({"param:" + k, stat_of(vals["param:" + k])});
    // transfer (detection): one fixed parameter set per item, its metrics over the items
    {
      std::map<std::string, std::vector<double>> tv;
      std::vector<std::string> names;
      for (const auto& r : items_) {
        if (!r.transfer) continue;
        if (s.transfer_params.empty()) s.transfer_params = r.transfer->params;
        for (const auto& [m, v] : r.transfer->metrics) {
          if (std::find(names.begin(), names.end(), m) == names.end()) names.push_back(m);
          tv[m].push_back(r.transfer->failed ? NAN : v);
        }
      }
      std::stable_partition(names.begin(), names.end(), [&](const std::string& m) { return m == metric_; });
      for (const auto& m : names) s.transfer.push_back({m, stat_of(tv[m])});
    }
    // TAGP over all trials
    std::vector<const ItemResult*> all;
    for (const auto& r : items_) all.push_back(&r);
    if (global_ && !items_.empty() && e_.grid_size() > 0) {
      const Global gp = choose(all);
      std::vector<double> v;
      for (const auto* r : all) v.push_back(value_at(*r, gp, metric_));
      s.tagp.push_back({metric_, stat_of(v)});
      for (const std::string& m : study_.tagp_also()) {
        std::vector<double> c;
        for (const auto* r : all) c.push_back(value_at(*r, gp, m));
        if (!c.empty()) s.tagp.push_back({m, stat_of(c)});
      }
      s.tagp_params = params_of(gp);
      std::vector<std::size_t> ids;
      for (const auto& r : items_) ids.push_back(r.item);
      if (refine_) refine(gp, ids, s);
      // held-out: the grid point chosen on the tuning items, refined on them when the study refines
      const auto held_out = [&](const std::vector<const ItemResult*>& train, const std::vector<const ItemResult*>& test) {
        const Global hp = choose(train);
        std::vector<std::size_t> tune, score;
        for (const auto* r : train) tune.push_back(r->item);
        for (const auto* r : test) score.push_back(r->item);
        const auto rp = refine_ ? study_.refine_global(source_, a_, e_, e_.grid_point(hp.g), ids, tune, score) : std::nullopt;
        std::vector<double> v;
        for (std::size_t k = 0; k < test.size(); ++k)
          v.push_back(rp && rp->metrics.size() == test.size() ? metric_value(rp->metrics[k], metric_) : value_at(*test[k], hp, metric_));
        return v;
      };
      std::vector<double> held;
      if (cfg_.split == "half" && items_.size() >= 2) {
        const std::size_t half = items_.size() / 2;
        held = held_out({all.begin(), all.begin() + static_cast<long>(half)}, {all.begin() + static_cast<long>(half), all.end()});
      } else if (cfg_.split == "loo" && items_.size() >= 2) {
        for (std::size_t i = 0; i < all.size(); ++i) {
          std::vector<const ItemResult*> train;
          for (std::size_t k = 0; k < all.size(); ++k)
            if (k != i) train.push_back(all[k]);
          held.push_back(held_out(train, {all[i]}).front());
        }
      }
      if (!held.empty()) s.heldout.push_back({metric_, stat_of(held)});
    }
    return s;
  }

 private:
  /// The study's refinement of the TAGP: its metrics per item replace the grid point's.
  void refine(const Global& gp, const std::vector<std::size_t>& ids, RowSummary& s) const {
    const auto rp = study_.refine_global(source_, a_, e_, e_.grid_point(gp.g), ids, ids, ids);
    if (!rp || rp->metrics.size() != ids.size()) return;
    std::vector<std::string> names;
    std::map<std::string, std::vector<double>> vals;
    for (const auto& ms : rp->metrics)
      for (const auto& m : ms) {
        if (!vals.count(m.name)) names.push_back(m.name);
        vals[m.name].push_back(m.value);
      }
    s.tagp.clear();
    for (const auto& n : names) s.tagp.push_back({n, stat_of(vals[n])});
    for (const auto& [k, v] : numeric_params(params_text(rp->params), e_)) s.tagp_params[k] = v;
  }

  const ExperimentConfig& cfg_;
  const std::string& metric_;
  const Study& study_;
  std::size_t a_;
  const AlgorithmEntry& e_;
  std::size_t cell_;
  std::vector<ItemResult> items_;
  bool max_;
  const Source& source_;
  bool refine_, global_;
};

}  // namespace

namespace {

/// trials.csv -> [algorithm][cell] -> item -> result; also each item's recording and the work items
/// whose rows warned about poor coverage, per label.
using Results = std::vector<std::vector<std::map<std::size_t, ItemResult>>>;

Results read_trials(const Plan& plan, const fs::path& dir, std::map<std::size_t, std::string>& recording_of,
                    std::map<std::string, std::set<std::string>>& poor_coverage) {
  const ExperimentConfig& cfg = plan.cfg;
  const std::string origin = (dir / "trials.csv").string();
  const CsvTable trials = read_csv_file(origin);
  TrialRows check(plan);  // a row that does not belong to the plan is named, never summarised
  check.header(trials.header, origin);
  const int c_item = trials.column("item"), c_cell = trials.column("cell"), c_label = trials.column("label"),
            c_stage = trials.column("stage"), c_grid = trials.column("grid_cell"), c_params = trials.column("params"),
            c_metric = trials.column("metric"), c_value = trials.column("value"), c_status = trials.column("status"),
            c_recording = trials.column("recording");
  std::map<std::string, std::size_t> by_label;
  for (std::size_t a = 0; a < cfg.algorithms.size(); ++a) by_label[cfg.algorithms[a].label] = a;
  Results res(cfg.algorithms.size(), std::vector<std::map<std::size_t, ItemResult>>(cfg.cells.size()));
  for (std::size_t k = 0; k < trials.rows.size(); ++k) {
    const auto& row = trials.rows[k];
    check.row(row, fmt::format("{}:{}", origin, k + 2));  // line k + 2: after the header
    const std::size_t a = by_label.at(row[c_label]);
    const std::size_t cell = std::stoul(row[c_cell]), item = std::stoul(row[c_item]), g = std::stoul(row[c_grid]);
    ItemResult& r = res[a][cell][item];
    r.item = item;
    recording_of[item] = row[c_recording];
    Point* p;
    if (row[c_stage] == "tuned") {
      if (!r.tuned) r.tuned = Point{};
      p = &*r.tuned;
    } else if (row[c_stage] == "transfer") {
      if (!r.transfer) r.transfer = Point{};
      p = &*r.transfer;
    } else {
      if (r.grid.size() <= g) r.grid.resize(g + 1);
      p = &r.grid[g];
    }
    p->params = row[c_params];
    const double v = row[c_value] == "nan" ? NAN : std::stod(row[c_value]);
    p->metrics[row[c_metric]] = v;
    if (row[c_status].rfind("failed", 0) == 0) p->failed = true;
    if (row[c_status].rfind("warning:poor_coverage", 0) == 0) poor_coverage[row[c_label]].insert(row[c_item]);
  }
  check.complete(origin);
  return res;
}

/// The counts sidecars: per item, per algorithm that ran on its cell, per grid cell: n + n Confusion.
void read_counts(const Plan& plan, const fs::path& dir, Results& res) {
  const ExperimentConfig& cfg = plan.cfg;
  for (std::size_t cell = 0; cell < cfg.cells.size(); ++cell) {
    std::set<std::size_t> items;
    for (std::size_t a = 0; a < cfg.algorithms.size(); ++a)
      for (const auto& [i, r] : res[a][cell]) items.insert(i);
    for (std::size_t i : items) {
      const fs::path f = dir / "counts" / fmt::format("{:06d}.bin", i);
      if (!fs::exists(f)) continue;
      const std::string bin = read_file(f);
      std::size_t pos = 0;
      for (std::size_t a = 0; a < cfg.algorithms.size(); ++a) {
        const auto& e = cfg.algorithms[a];
        if (!e.cells.empty() && std::find(e.cells.begin(), e.cells.end(), cell) == e.cells.end()) continue;
        ItemResult& r = res[a][cell][i];
        r.counts.resize(e.grid_size());
        for (std::size_t g = 0; g < e.grid_size(); ++g) {
          std::uint32_t n = 0;
          if (pos + sizeof n > bin.size()) throw std::runtime_error(f.string() + ": truncated counts file");
          std::memcpy(&n, bin.data() + pos, sizeof n);
          pos += sizeof n;
          r.counts[g].resize(n);
          if (pos + n * sizeof(Confusion) > bin.size()) throw std::runtime_error(f.string() + ": truncated counts file");
          if (n > 0) std::memcpy(r.counts[g].data(), bin.data() + pos, n * sizeof(Confusion));  // data() may be null
          pos += n * sizeof(Confusion);
        }
      }
    }
  }
}

/// Every row over the items of the given recordings (copied), or over all its items (moved: last).
std::vector<RowSummary> summarise_rows(const Plan& plan, Results& res, const std::map<std::size_t, std::string>& recording_of,
                                       const std::vector<std::string>* recordings, bool refine, bool global) {
  std::vector<RowSummary> out;
  for (std::size_t cell = 0; cell < plan.cfg.cells.size(); ++cell)
    for (std::size_t a = 0; a < plan.cfg.algorithms.size(); ++a) {
      std::vector<ItemResult> items;
      for (auto& [i, r] : res[a][cell]) {
        if (recordings == nullptr)
          items.push_back(std::move(r));
        else if (std::find(recordings->begin(), recordings->end(), recording_of.at(i)) != recordings->end())
          items.push_back(r);
      }
      if (!items.empty()) out.push_back(Summariser(plan, a, cell, std::move(items), refine, global).run());
    }
  return out;
}

}  // namespace

Summary summarise(const Plan& plan, const fs::path& dir, bool refine, bool global) {
  Summary out;
  std::map<std::string, std::set<std::string>> poor;
  std::map<std::size_t, std::string> recording_of;
  Results res = read_trials(plan, dir, recording_of, poor);
  for (const auto& [label, items] : poor) out.poor_coverage[label] = items.size();
  read_counts(plan, dir, res);
  // The tables that name recordings get their rows over those items only (one summary per list).
  std::map<std::vector<std::string>, std::vector<RowSummary>> by_recordings;
  for (const auto& spec : plan.cfg.tables) {
    if (spec.recordings.empty()) continue;
    auto [it, fresh] = by_recordings.try_emplace(spec.recordings);
    if (fresh) it->second = summarise_rows(plan, res, recording_of, &spec.recordings, refine, global);
    out.table_rows[spec.stem] = it->second;
  }
  out.rows = summarise_rows(plan, res, recording_of, nullptr, refine, global);
  return out;
}

void write_summary_csv(const fs::path& dir, const Summary& summary) {
  std::string out = csv_line({"cell", "cell_label", "algorithm", "label", "stat", "quantity", "mean", "sd", "n", "n_failed"});
  for (const auto& r : summary.rows) {
    auto emit = [&](const char* stat, const std::vector<std::pair<std::string, Stat>>& xs) {
      for (const auto& [q, s] : xs)
        out += csv_line({std::to_string(r.cell), r.cell_label, r.algorithm, r.label, stat, q, fmt_num(s.mean), fmt_num(s.sd),
                         std::to_string(s.n), std::to_string(s.n_failed)});
    };
    emit("optimum", r.optimum);
    emit("tagp", r.tagp);
    for (const auto& [k, v] : r.tagp_params)
      out += csv_line({std::to_string(r.cell), r.cell_label, r.algorithm, r.label, "tagp", "param:" + k, fmt_num(v), "0", "1", "0"});
    emit("heldout", r.heldout);
    emit("transfer", r.transfer);
  }
  write_file_atomic(dir / "summary.csv", out);
}

}  // namespace imubench::engine
