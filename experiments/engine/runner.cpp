#include "experiments/engine/runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <mutex>
#include <nlohmann/json.hpp>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/execute.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/summary.hpp"
#include "experiments/engine/table_writers.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

std::string item_name(std::size_t item) { return fmt::format("{:06d}", item); }
fs::path item_file(const fs::path& dir, std::size_t i) { return dir / "items" / (item_name(i) + ".csv"); }
fs::path counts_file(const fs::path& dir, std::size_t i) { return dir / "counts" / (item_name(i) + ".bin"); }

/// config.resolved.toml's record of each continuous tuner's search space.
std::string tuner_space_toml(const Plan& plan) {
  std::string s;
  for (std::size_t a = 0; a < plan.cfg.algorithms.size(); ++a) {
    const AlgorithmEntry& e = plan.cfg.algorithms[a];
    if (e.tuner == "grid") continue;
    std::string line;
    for (std::size_t k = 0; k < e.tune.size(); ++k)
      line += fmt::format("{}{} = \"{}\"", k ? ", " : "", e.tune[k], plan.spaces[a].log10[k] ? "log10" : "linear");
    s += fmt::format("# {} ({}): {{ {} }}\n", e.label, e.tuner, line);
  }
  return s.empty() ? s : "\n# ---- continuous tuners' search space per tuned parameter (log10: bounds > 0 spanning >= 2 decades)\n" + s;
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
  std::string all = csv_line(trials_header());
  for (std::size_t i = 0; i < items; ++i) {
    const fs::path f = item_file(out, i);
    if (!fs::exists(f)) return false;
    all += read_file(f);
  }
  write_file_atomic(out / "trials.csv", all);
  return true;
}

}  // namespace

ExperimentConfig config_of_run(const fs::path& dir) {
  const auto m = nlohmann::json::parse(read_file(dir / "manifest.json"));
  LoadOptions lo;
  lo.quick = m.at("quick").get<bool>();
  lo.trials = m.at("trials").get<std::size_t>();
  return parse_config(read_file(dir / "config.toml"), m.at("config").get<std::string>(), lo);
}

namespace {

/// The stages after the work items: summary.csv, the tables, the study's passes over them.
void finish_run(const Plan& plan, const fs::path& dir) {
  const Summary summary = summarise(plan, dir);
  write_summary_csv(dir, summary);
  TableInputs in;
  in.cfg = &plan.cfg;
  in.metric = plan.metric;
  in.trials = plan.trials;
  in.larger_is_better = plan.maximize;
  in.run_id = fs::exists(dir / "manifest.json") ? manifest_id(dir) : "unknown";
  in.reference_dir = plan.workspace.reference / "thesis";
  in.poor_coverage = summary.poor_coverage;
  write_tables(dir, build_tables(in, summary.rows, summary.table_rows));
  run_stages(plan, StudyStage::At::after_tables, dir);
}

/// Runs the work items of `todo` over OpenMP threads, each written atomically (rows last: an item
/// is done when its rows exist); returns each entry's summed thread time.
std::vector<double> run_items(const Plan& plan, const fs::path& out, const std::vector<std::size_t>& todo, const RunOptions& o) {
  std::vector<std::vector<double>> per_thread(static_cast<std::size_t>(omp_get_max_threads()),
                                              std::vector<double>(plan.cfg.algorithms.size(), 0.0));
  Progress progress(todo.size(), o);
  std::string first_error;
  std::mutex err_m;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const std::size_t i = todo[j];
    try {
      const SourceItem it = plan.source->load(i);
      ItemOutput r = run_item(plan, it, per_thread[static_cast<std::size_t>(omp_get_thread_num())], o.reuse_from_entry);
      if (!o.reuse_items.empty()) {  // run --with: the base run's rows of the earlier entries, then the new ones
        r.rows = read_file(item_file(o.reuse_items, i)) + r.rows;
        r.counts = read_file(counts_file(o.reuse_items, i)) + r.counts;
      }
      write_file_atomic(counts_file(out, i), r.counts);
      write_file_atomic(item_file(out, i), r.rows);  // last: marks the item done
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(err_m);
      if (first_error.empty()) first_error = fmt::format("work item {}: {}", i, e.what());
    }
    progress.tick();
  }
  if (!first_error.empty()) throw std::runtime_error(first_error);
  std::vector<double> seconds(plan.cfg.algorithms.size(), 0.0);
  for (const auto& t : per_thread)
    for (std::size_t a = 0; a < seconds.size(); ++a) seconds[a] += t[a];
  return seconds;
}

/// Every entry's grid points, in the order of trials.csv's grid_cell and of the counts sidecars
/// (the figure scripts read them with the counts).
std::string grid_csv(const ExperimentConfig& cfg) {
  std::string grid = csv_line({"label", "grid_cell", "cells", "params"});
  for (const auto& e : cfg.algorithms) {
    std::string cells;
    for (std::size_t c : e.cells) cells += fmt::format("{}{}", cells.empty() ? "" : ";", c);
    for (std::size_t g = 0; g < e.grid_size(); ++g) grid += csv_line({e.label, std::to_string(g), cells, params_text(e.grid_point(g))});
  }
  return grid;
}

/// A fresh run never mixes with an old one; a resumed one keeps its finished items.
void prepare_folder(const fs::path& out, bool resume) {
  if (!resume && fs::exists(out / "manifest.json"))
    for (const char* sub : {"items", "counts"}) fs::remove_all(out / sub);
  fs::create_directories(out / "items");
  fs::create_directories(out / "counts");
}

}  // namespace

std::string run_experiment(const std::string& config_path, const RunOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.shard_n < 1 || o.shard_k < 1 || o.shard_k > o.shard_n)
    throw std::invalid_argument(fmt::format("--shard {}/{}: need 1 <= k <= N", o.shard_k, o.shard_n));
  LoadOptions lo;
  lo.quick = o.quick;
  lo.trials = o.trials;
  const std::unique_ptr<const Plan> plan =
      make_plan(o.config_text.empty() ? load_config(config_path, lo) : parse_config(o.config_text, config_path, lo), Workspace::current());
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const fs::path out = o.out.empty() ? plan->workspace.run_dir(plan->cfg.name, o.quick) : fs::path(o.out);

  prepare_folder(out, o.resume);
  write_file_atomic(out / "config.toml", plan->cfg.text);
  write_file_atomic(out / "config.resolved.toml", "# resolved configuration of " + config_path + "\n" + plan->cfg.text +
                                                      "\n# ---- resolved source\n" + plan->source->resolved_toml() +
                                                      tuner_space_toml(*plan));
  write_file_atomic(out / "grid.csv", grid_csv(plan->cfg));

  const auto t_prepare = std::chrono::steady_clock::now();
  run_stages(*plan, StudyStage::At::before_items, out);
  RunTimes times;
  times.prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prepare).count();

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan->items; ++i) {
    if (i % o.shard_n + 1 != o.shard_k) continue;
    if (o.resume && fs::exists(item_file(out, i))) continue;
    todo.push_back(i);
  }
  const std::vector<double> seconds = run_items(*plan, out, todo, o);
  for (std::size_t a = 0; a < plan->cfg.algorithms.size(); ++a) times.algorithm_s.emplace_back(plan->cfg.algorithms[a].label, seconds[a]);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_manifest(out, *plan, config_path, todo.size(), o.shard_k, o.shard_n, wall, times);
  if (assemble_trials(out, plan->items)) finish_run(*plan, out);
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
  const std::unique_ptr<const Plan> plan = make_plan(config_of_run(dir), Workspace::current());
  if (!assemble_trials(dir, plan->items)) throw std::runtime_error(dir + ": the run is incomplete (some work items are missing)");
  run_stages(*plan, StudyStage::At::before_items, dir);  // deterministic: the same common thresholds as the run
  finish_run(*plan, dir);
}

}  // namespace imubench::engine
