#include "experiments/engine/runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>

#include "algorithms/registry.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/engine/source.hpp"
#include "experiments/engine/study.hpp"
#include "experiments/engine/summary.hpp"
#include "experiments/engine/tuners.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

const std::vector<std::string> kTrialsHeader{"item", "cell", "cell_label", "trial", "recording", "data_seed", "algorithm",
                                             "label", "stage", "grid_cell", "params", "metric", "value", "status"};

std::string params_text(const ParamSet& ps) {
  std::string s;
  for (const auto& [k, v] : ps) s += (s.empty() ? "" : ";") + k + "=" + param_value_str(v);
  return s;
}

std::string item_name(std::size_t item) { return fmt::format("{:06d}", item); }

/// The registry's description of parameter `name` of the entry's algorithm (nullptr if unknown).
const ParamSpec* spec_of(const AlgorithmEntry& e, const std::string& name) {
  if (const AlgorithmInfo* info = find_algorithm(e.name))
    for (const auto& s : info->params)
      if (s.name == name) return &s;
  return nullptr;
}

bool is_integer_param(const AlgorithmEntry& e, const std::string& name) {
  const ParamSpec* s = spec_of(e, name);
  return s != nullptr && s->type == ParamType::integer;
}

/// Which tuned coordinates the tuner searches in log10 (the one rule: tuners.hpp log10_space; an
/// integer parameter stays linear, it is rounded at every evaluation).
std::vector<bool> log10_coordinates(const AlgorithmEntry& e) {
  std::vector<bool> l;
  for (std::size_t k = 0; k < e.tune.size(); ++k)
    l.push_back(!is_integer_param(e, e.tune[k]) && log10_space(e.bounds[k].first, e.bounds[k].second));
  return l;
}

/// config.resolved.toml's record of each continuous tuner's search space.
std::string tuner_space_toml(const ExperimentConfig& cfg) {
  std::string s;
  for (const AlgorithmEntry& e : cfg.algorithms) {
    if (e.tuner == "grid") continue;
    const std::vector<bool> l = log10_coordinates(e);
    std::string line;
    for (std::size_t k = 0; k < e.tune.size(); ++k) line += fmt::format("{}{} = \"{}\"", k ? ", " : "", e.tune[k], l[k] ? "log10" : "linear");
    s += fmt::format("# {} ({}): {{ {} }}\n", e.label, e.tuner, line);
  }
  return s.empty() ? s : "\n# ---- continuous tuners' search space per tuned parameter (log10: bounds > 0 spanning >= 2 decades)\n" + s;
}

/// Overrides the coordinates of `start` named in the entry's `start` key with the earlier rows'
/// tuned optima on this item (`tuned`, indexed like cfg.algorithms); a failed status when such a row
/// has no optimum or its value lies outside this entry's bounds (the value is set either way, so the
/// row's params show what was refused).
Status apply_tuned_starts(const ExperimentConfig& cfg, const AlgorithmEntry& e,
                          const std::vector<std::optional<std::vector<double>>>& tuned, ParamSet& start) {
  for (const TunedStart& s : e.start) {
    const AlgorithmEntry& from = cfg.algorithms[s.row];
    const std::string& name = e.tune[s.param];
    if (!tuned[s.row])
      return Status::failed("start_row_failed", fmt::format("{}: row '{}' has no tuned optimum on this item", name, from.label));
    const double x = (*tuned[s.row])[s.row_param];
    const auto [lo, hi] = e.bounds[s.param];
    start[name] = x;
    if (!(x >= lo && x <= hi))
      return Status::failed("start_out_of_bounds", fmt::format("{} = {} from row '{}' is outside [{}, {}]", name, x, from.label, lo, hi));
  }
  return {};
}

/// The rows of one evaluation.
void append_rows(std::string& out, const SourceItem& it, const ExperimentConfig& cfg, const AlgorithmEntry& e,
                 const char* stage, std::size_t grid_cell, const ParamSet& ps, const Evaluation& ev) {
  const std::string status = ev.status.str();
  const std::vector<MetricValue> failed{{cfg.metric, NAN}};
  for (const auto& m : ev.metrics.empty() ? failed : ev.metrics)
    out += csv_line({std::to_string(it.item), std::to_string(it.cell), cfg.cells[it.cell].label, std::to_string(it.trial), it.id,
                     std::to_string(it.data_seed), e.name, e.label, stage, std::to_string(grid_cell), params_text(ps), m.name,
                     fmt_num(ev.status.is_failed() ? NAN : m.value), status});
}

Evaluation safe_evaluate(const Study& study, const SourceItem& it, std::size_t a, const AlgorithmEntry& e, const ParamSet& ps) {
  try {
    return study.evaluate(it, a, e, ps);
  } catch (const std::exception& ex) {
    Evaluation ev;
    ev.status = Status::failed("exception", ex.what());
    return ev;
  }
}

/// Evaluates every algorithm of one work item; returns the CSV fragment and the counts sidecar and
/// adds each entry's wall time to `seconds` (indexed like cfg.algorithms).
std::pair<std::string, std::string> run_item(const ExperimentConfig& cfg, const Study& study, const SourceItem& it,
                                             std::vector<double>& seconds) {
  std::string rows, counts;
  // Each row's tuned optimum on this item (empty when it failed or did not run), for the rows
  // whose `start` reads it; filled in config order, so only earlier rows are ever read.
  std::vector<std::optional<std::vector<double>>> tuned(cfg.algorithms.size());
  for (std::size_t a = 0; a < cfg.algorithms.size(); ++a) {
    const AlgorithmEntry& e = cfg.algorithms[a];
    if (!e.cells.empty() && std::find(e.cells.begin(), e.cells.end(), it.cell) == e.cells.end()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    struct AddTime {  // on every exit of this entry's iteration, including the `continue` below
      std::chrono::steady_clock::time_point t0;
      double& acc;
      ~AddTime() { acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
    } add_time{t0, seconds[a]};
    const bool maximize = study.maximize(cfg.metric);
    std::size_t best = 0;
    double best_v = NAN;
    const bool compact = study.compact_grid_rows();
    Evaluation best_ev;
    for (std::size_t g = 0; g < e.grid_size(); ++g) {
      const ParamSet ps = e.grid_point(g);
      Evaluation ev = safe_evaluate(study, it, a, e, ps);
      if (!compact) append_rows(rows, it, cfg, e, "grid", g, ps, ev);
      const double v = ev.status.is_failed() ? NAN : ev.value(cfg.metric);
      const auto n = static_cast<std::uint32_t>(ev.counts.size());
      counts.append(reinterpret_cast<const char*>(&n), sizeof n);
      counts.append(reinterpret_cast<const char*>(ev.counts.data()), ev.counts.size() * sizeof(Confusion));
      const bool better = std::isfinite(v) && (!std::isfinite(best_v) || (maximize ? v > best_v : v < best_v));
      if (better) {
        best_v = v;
        best = g;
      }
      if (compact && (better || g == 0)) {
        ev.counts.clear();
        best_ev = std::move(ev);
      }
    }
    if (compact && e.grid_size() > 0) append_rows(rows, it, cfg, e, "grid", best, e.grid_point(best), best_ev);
    for (const auto& x : study.extra_evaluations(it, a, e)) append_rows(rows, it, cfg, e, x.stage.c_str(), 0, x.params, x.ev);
    if (e.tuner == "grid") continue;
    // Continuous tuning from the best grid point, within the entry's bounds, scales in log10
    // (log10_coordinates); `start` overrides some coordinates with an earlier row's tuned optimum
    // (spec-orientation §5).
    ParamSet start = e.grid_point(best);
    const Status start_status = apply_tuned_starts(cfg, e, tuned, start);
    TuneProblem p;
    // A tuned parameter starts at its start point's value, else at its default, else mid-bounds.
    const auto numeric = [](const ParamValue& v, double& x) {
      if (const auto* d = std::get_if<double>(&v)) x = *d;
      else if (const auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<double>(*i);
    };
    for (std::size_t k = 0; k < e.tune.size(); ++k) {
      double x0 = 0.5 * (e.bounds[k].first + e.bounds[k].second);
      if (const auto it0 = start.find(e.tune[k]); it0 != start.end()) numeric(it0->second, x0);
      else if (const ParamSpec* spec = spec_of(e, e.tune[k])) numeric(spec->default_value, x0);
      p.x0.push_back(x0);
      p.lo.push_back(e.bounds[k].first);
      p.hi.push_back(e.bounds[k].second);
    }
    p.log10 = log10_coordinates(e);
    std::vector<bool> integer;
    for (const auto& name : e.tune) integer.push_back(is_integer_param(e, name));
    auto to_params = [&](const std::vector<double>& x) {
      ParamSet ps = start;
      for (std::size_t k = 0; k < x.size(); ++k) {
        if (integer[k]) ps[e.tune[k]] = static_cast<std::int64_t>(std::llround(x[k]));
        else ps[e.tune[k]] = x[k];
      }
      return ps;
    };
    const double sign = maximize ? -1.0 : 1.0;
    p.objective = [&](const std::vector<double>& x) {
      const Evaluation ev = safe_evaluate(study, it, a, e, to_params(x));
      const double v = ev.status.is_failed() ? NAN : ev.value(cfg.metric);
      return std::isfinite(v) ? sign * v : 1e300;
    };
    p.residuals = [&](const std::vector<double>& x) { return safe_evaluate(study, it, a, e, to_params(x)).residuals; };
    TuneResult r;
    Evaluation ev;
    if (start_status.is_failed()) {
      ev.status = start_status;
      append_rows(rows, it, cfg, e, "tuned", best, start, ev);
      continue;
    }
    try {
      r = run_tuner(e.tuner, p);
      ev = safe_evaluate(study, it, a, e, to_params(r.x));
      if (!r.converged && !ev.status.is_failed()) ev.status = Status::warning("no_convergence", r.message);
    } catch (const std::exception& ex) {
      ev.status = Status::failed("tuner", ex.what());
      r.x = p.x0;
    }
    if (!ev.status.is_failed()) tuned[a] = r.x;
    append_rows(rows, it, cfg, e, "tuned", best, to_params(r.x), ev);
  }
  return {rows, counts};
}

class Progress {
 public:
  Progress(std::size_t total, const RunOptions& o) : total_(total), start_(std::chrono::steady_clock::now()) {
    mode_ = o.quiet ? "none" : o.progress;
    if (mode_ == "auto") mode_ = ::isatty(2) ? "tty" : "none";
  }
  void tick() {
    const std::size_t d = ++done_;
    if (mode_ == "none") return;
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(m_);
    if (d != total_ && now - last_ < std::chrono::milliseconds(mode_ == "plain" ? 5000 : 200)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = el > 0 ? static_cast<double>(d) / el : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - d) / rate : 0.0;
    const std::string line = fmt::format("{}/{} work items, {:.1f} items/s, ETA {:.0f} s", d, total_, rate, eta);
    if (mode_ == "tty") std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), d == total_ ? "\n" : "");
    else std::fprintf(stderr, "%s\n", line.c_str());
  }

 private:
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::string mode_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex m_;
};

/// trials.csv = header + every item fragment in index order; false when some item is missing.
bool assemble_trials(const fs::path& out, std::size_t items) {
  std::string all = csv_line(kTrialsHeader);
  for (std::size_t i = 0; i < items; ++i) {
    const fs::path f = out / "items" / (item_name(i) + ".csv");
    if (!fs::exists(f)) return false;
    all += read_file(f);
  }
  write_file_atomic(out / "trials.csv", all);
  return true;
}

ExperimentConfig config_of_run(const fs::path& dir) {
  const auto m = nlohmann::json::parse(read_file(dir / "manifest.json"));
  LoadOptions lo;
  lo.quick = m.at("quick").get<bool>();
  lo.trials = m.at("trials").get<std::size_t>();
  ExperimentConfig cfg = parse_config(read_file(dir / "config.toml"), m.at("config").get<std::string>(), lo);
  return cfg;
}

}  // namespace

std::string default_out_dir(const std::string& config_path, bool quick) {
  const std::string stem = fs::path(config_path).stem().string();
  return (fs::path(IMUBENCH_SOURCE_DIR) / "results" / (quick ? "quick/runs" : "runs") / stem).string();
}

std::string run_experiment(const std::string& config_path, const RunOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  LoadOptions lo;
  lo.quick = o.quick;
  lo.trials = o.trials;
  const ExperimentConfig cfg_loaded = load_config(config_path, lo);
  ExperimentConfig cfg = cfg_loaded;
  if (o.shard_n < 1 || o.shard_k < 1 || o.shard_k > o.shard_n)
    throw std::invalid_argument(fmt::format("--shard {}/{}: need 1 <= k <= N", o.shard_k, o.shard_n));
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const fs::path out = o.out.empty() ? default_out_dir(config_path, o.quick) : o.out;

  Source source(cfg);  // validates every source cell before any trial
  auto study = make_study(cfg);
  if (cfg.metric.empty()) cfg.metric = study->default_metric();
  cfg.trials = source.trials();
  const std::size_t items = source.items();

  fs::create_directories(out / "items");
  fs::create_directories(out / "counts");
  if (!o.resume && fs::exists(out / "manifest.json")) {  // a fresh run never mixes with an old one
    fs::remove_all(out / "items");
    fs::remove_all(out / "counts");
    fs::create_directories(out / "items");
    fs::create_directories(out / "counts");
  }
  write_file_atomic(out / "config.toml", cfg.text);
  write_file_atomic(out / "config.resolved.toml",
                    "# resolved configuration of " + config_path + "\n" + cfg.text + "\n# ---- resolved source\n" + source.resolved_toml() + tuner_space_toml(cfg));
  // Every entry's grid points, in the order of trials.csv's grid_cell and of the counts sidecars
  // (the figure scripts read them with the counts).
  std::string grid = csv_line({"label", "grid_cell", "cells", "params"});
  for (const auto& e : cfg.algorithms) {
    std::string cells;
    for (std::size_t c : e.cells) cells += (cells.empty() ? "" : ";") + std::to_string(c);
    for (std::size_t g = 0; g < e.grid_size(); ++g) grid += csv_line({e.label, std::to_string(g), cells, params_text(e.grid_point(g))});
  }
  write_file_atomic(out / "grid.csv", grid);

  const auto t_prepare = std::chrono::steady_clock::now();
  study->prepare(source, cfg.algorithms);
  RunTimes times;
  times.prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prepare).count();
  std::vector<std::vector<double>> per_thread(static_cast<std::size_t>(omp_get_max_threads()),
                                              std::vector<double>(cfg.algorithms.size(), 0.0));

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < items; ++i) {
    if (i % o.shard_n + 1 != o.shard_k) continue;
    if (o.resume && fs::exists(out / "items" / (item_name(i) + ".csv"))) continue;
    todo.push_back(i);
  }
  Progress progress(todo.size(), o);
  std::string first_error;
  std::mutex err_m;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const std::size_t i = todo[j];
    try {
      const SourceItem it = source.load(i);
      auto [rows, counts] = run_item(cfg, *study, it, per_thread[static_cast<std::size_t>(omp_get_thread_num())]);
      write_file_atomic(out / "counts" / (item_name(i) + ".bin"), counts);
      write_file_atomic(out / "items" / (item_name(i) + ".csv"), rows);  // last: marks the item done
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(err_m);
      if (first_error.empty()) first_error = fmt::format("work item {}: {}", i, e.what());
    }
    progress.tick();
  }
  if (!first_error.empty()) throw std::runtime_error(first_error);

  for (std::size_t a = 0; a < cfg.algorithms.size(); ++a) {
    double s = 0.0;
    for (const auto& t : per_thread) s += t[a];
    times.algorithm_s.emplace_back(cfg.algorithms[a].label, s);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_manifest(out, cfg, config_path, o.quick, items, todo.size(), o.shard_k, o.shard_n, wall, times);
  if (assemble_trials(out, items)) write_summary_and_tables(out, cfg, *study, &source);
  return out.string();
}

void merge_runs(const std::vector<std::string>& dirs, const std::string& out_s) {
  if (dirs.empty()) throw std::invalid_argument("merge: give at least one run folder");
  const fs::path out = out_s;
  const ExperimentConfig first = config_of_run(dirs.front());
  fs::create_directories(out / "items");
  fs::create_directories(out / "counts");
  double wall = 0;
  std::size_t items = 0;
  for (const auto& d : dirs) {
    const auto m = nlohmann::json::parse(read_file(fs::path(d) / "manifest.json"));
    if (read_file(fs::path(d) / "config.toml") != first.text) throw std::runtime_error("merge: " + d + " ran a different config");
    wall += m.at("wall_time_s").get<double>();
    items = m.at("work_items").get<std::size_t>();
    for (const char* sub : {"items", "counts"})
      for (const auto& f : fs::directory_iterator(fs::path(d) / sub))
        if (f.path().extension() == ".csv" || f.path().extension() == ".bin")
          write_file_atomic(out / sub / f.path().filename(), read_file(f.path()));
  }
  for (const char* f : {"config.toml", "config.resolved.toml", "grid.csv"})
    if (fs::exists(fs::path(dirs.front()) / f)) write_file_atomic(out / f, read_file(fs::path(dirs.front()) / f));
  auto m = nlohmann::json::parse(read_file(fs::path(dirs.front()) / "manifest.json"));
  m["wall_time_s"] = wall;
  m["merged_from"] = dirs;
  m["shard"] = "merged";
  write_file_atomic(out / "manifest.json", m.dump(2) + "\n");
  if (!assemble_trials(out, items)) throw std::runtime_error("merge: some work items are missing (run every shard first)");
  report_run(out_s);
}

void report_run(const std::string& dir) {
  ExperimentConfig cfg = config_of_run(dir);
  Source source(cfg);
  auto study = make_study(cfg);
  if (cfg.metric.empty()) cfg.metric = study->default_metric();
  if (!assemble_trials(dir, source.items())) throw std::runtime_error(dir + ": the run is incomplete (some work items are missing)");
  study->prepare(source, cfg.algorithms);  // deterministic: the same common thresholds as the run
  write_summary_and_tables(dir, cfg, *study, &source);
}

}  // namespace imubench::engine
