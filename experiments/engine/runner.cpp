#include "experiments/engine/runner.hpp"

#include <fcntl.h>
#include <omp.h>
#include <stdio.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "experiments/engine/config.hpp"
#include "experiments/engine/csv.hpp"
#include "experiments/engine/execute.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/run_folder.hpp"
#include "experiments/engine/summary.hpp"
#include "experiments/engine/table_writers.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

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

/// Every work item of a run folder checked (run_folder.hpp check_item): the missing ones and the
/// damaged ones, each named; the rows of trials.csv when none is either.
struct Assembly {
  std::vector<std::size_t> missing;
  std::vector<std::string> damaged;
  std::string trials;
};

Assembly check_items(const Plan& plan, const fs::path& dir) {
  Assembly a;
  a.trials = csv_line(trials_header());
  for (std::size_t i = 0; i < plan.items; ++i) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(item_file(dir, i), ec))) {
      a.missing.push_back(i);
      continue;
    }
    ItemCheck c = check_item(plan, dir, i);
    if (!c.problem.empty())
      a.damaged.push_back(std::move(c.problem));
    else if (a.damaged.empty())
      a.trials += c.rows;
  }
  return a;
}

/// Throws naming the damaged items (at most 10) of a folder, with what recomputes them.
void refuse_damaged(const fs::path& dir, const Assembly& a, const std::string& remedy) {
  if (a.damaged.empty()) return;
  std::string list;
  for (std::size_t k = 0; k < a.damaged.size() && k < 10; ++k) list += "\n  " + a.damaged[k];
  if (a.damaged.size() > 10) list += fmt::format("\n  ... and {} more", a.damaged.size() - 10);
  throw std::runtime_error(fmt::format("{}: {} damaged work item{}, nothing written:{}\n{}", dir.string(), a.damaged.size(),
                                       a.damaged.size() == 1 ? "" : "s", list, remedy));
}

/// The config a run folder ran, validated as it was (its binding's quick flag and trial count).
ExperimentConfig config_of_run(const fs::path& dir, const RunBinding& b) {
  LoadOptions lo;
  lo.quick = b.quick;
  lo.trials = b.trials;
  return parse_config(read_file(dir / "config.toml"), b.config, lo);
}

/// A folder's binding, or an error saying it is not a run folder of this imubench.
RunBinding binding_or_refuse(const fs::path& dir, const std::string& what) {
  if (auto b = read_binding(dir)) return *b;
  throw std::runtime_error(
      fmt::format("{}: {} has no run.json: not a run folder, or written by an imubench before run.json "
                  "(run its config again)",
                  what, dir.string()));
}

/// The body of config.resolved.toml: the config, every resolved source key, the tuners' spaces.
std::string resolved_toml(const Plan& plan) {
  return plan.cfg.text + "\n# ---- resolved source\n" + plan.source->resolved_toml() + tuner_space_toml(plan);
}

/// A run folder's plan, checked against the folder's binding (the binary must resolve the same).
std::unique_ptr<const Plan> plan_of_run(const fs::path& dir, const RunBinding& b, const std::string& what) {
  std::unique_ptr<const Plan> plan = make_plan(config_of_run(dir, b), Workspace::current());
  const std::string why = binding_mismatch(b, binding_of(*plan, b.config, resolved_toml(*plan), b.shard_k, b.shard_n));
  if (!why.empty()) throw std::runtime_error(fmt::format("{}: {}: {}", what, dir.string(), why));
  return plan;
}

}  // namespace

ExperimentConfig config_of_run(const fs::path& dir) { return config_of_run(dir, binding_or_refuse(dir, "run folder")); }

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
  std::unique_ptr<FolderLock> reuse_lock;  // run --with: the base run, read-locked and checked against its binding
  std::unique_ptr<const Plan> reuse_plan;
  if (!o.reuse_items.empty()) {
    reuse_lock = std::make_unique<FolderLock>(o.reuse_items, false);
    reuse_plan = plan_of_run(o.reuse_items, binding_or_refuse(o.reuse_items, "run --with"), "run --with");
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const std::size_t i = todo[j];
    try {
      const SourceItem it = plan.source->load(i);
      ItemOutput r = run_item(plan, it, per_thread[static_cast<std::size_t>(omp_get_thread_num())], o.reuse_from_entry);
      if (reuse_plan) {  // run --with: the base run's rows of the earlier entries (checked whole), then the new ones
        ItemCheck base = check_item(*reuse_plan, o.reuse_items, i);
        if (!base.problem.empty()) throw std::runtime_error(o.reuse_items + ": " + base.problem);
        r.rows = base.rows + r.rows;
        r.counts = read_file(counts_file(o.reuse_items, i)) + r.counts;
      }
      write_file_atomic(counts_file(out, i), r.counts);
      write_file_atomic(item_file(out, i), item_text(i, r.rows, r.counts));  // last: marks the item done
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

/// A fresh run replaces the run it finds (every file but the lock); a resumed one must be the same
/// run: same binding, every finished item in the shard resumed, a damaged item run again.
void prepare_folder(const Plan& plan, const fs::path& out, const RunBinding& now, bool resume) {
  if (!resume) clear_run_folder(out);
  if (const auto old = resume ? read_binding(out) : std::nullopt) {
    if (const std::string why = binding_mismatch(*old, now); !why.empty())
      throw std::runtime_error(
          fmt::format("--resume: {}: {}; run without --resume to replace it, or give another --out", out.string(), why));
    for (std::size_t i : items_present(out)) {
      if (i >= plan.items || !now.holds(i))
        throw std::runtime_error(
            fmt::format("--resume: {} holds work item {}, which is not in shard {} (it ran as shard {}): resume it "
                        "with --shard {}, or merge it",
                        out.string(), i, now.shard(), old->shard(), old->shard()));
      if (const ItemCheck c = check_item(plan, out, i); !c.problem.empty()) {
        std::fprintf(stderr, "imubench: warning: %s; running work item %zu again\n", c.problem.c_str(), i);
        fs::remove(item_file(out, i));
        fs::remove(counts_file(out, i));
      }
    }
  }
  fs::create_directories(out / "items");
  fs::create_directories(out / "counts");
}

/// Swaps a finished staging folder into place: `out` is replaced in one step (renameat2's exchange)
/// and only then is the old content removed; without one, the old folder is renamed away first.
void commit_folder(const fs::path& staging, const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(out, ec))) {
    fs::rename(staging, out);
    return;
  }
  const FolderLock lock(out, true);
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, out.c_str(), RENAME_EXCHANGE) != 0) {
    const fs::path old = staging.string() + ".old";
    fs::rename(out, old);
    fs::rename(staging, out);
    fs::remove_all(old);
    return;
  }
  fs::remove_all(staging);  // now the old content
}

/// The merge's inputs, checked: distinct folders (none the output), the same run in each, every work
/// item in exactly one of them and in its shard, every item whole. Returns the plan and each item's folder.
std::pair<std::unique_ptr<const Plan>, std::vector<fs::path>> check_merge_inputs(const std::vector<std::string>& dirs, const fs::path& out,
                                                                                 const RunBinding& first) {
  std::vector<RunBinding> b;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    std::error_code ec;
    for (std::size_t e = 0; e < d; ++e)
      if (fs::equivalent(dirs[d], dirs[e], ec)) throw std::runtime_error(fmt::format("merge: {} is given twice ({})", dirs[d], dirs[e]));
    if (fs::exists(out, ec) && fs::equivalent(dirs[d], out, ec))
      throw std::runtime_error("merge: --out " + out.string() + " is one of the inputs");
    b.push_back(binding_or_refuse(dirs[d], "merge"));
    if (const std::string why = binding_mismatch(b.back(), first); !why.empty())
      throw std::runtime_error(fmt::format("merge: {} is not a shard of the run in {}: {}", dirs[d], dirs.front(), why));
  }
  std::unique_ptr<const Plan> plan = plan_of_run(dirs.front(), first, "merge");
  std::vector<fs::path> owner(plan->items);
  for (std::size_t d = 0; d < dirs.size(); ++d)
    for (std::size_t i : items_present(dirs[d])) {
      if (i >= plan->items || !b[d].holds(i))
        throw std::runtime_error(fmt::format("merge: {} holds work item {}, which is not in its shard {}", dirs[d], i, b[d].shard()));
      if (!owner[i].empty())
        throw std::runtime_error(fmt::format("merge: work item {} is in both {} and {}", i, owner[i].string(), dirs[d]));
      owner[i] = dirs[d];
    }
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < plan->items; ++i)
    if (owner[i].empty()) missing.push_back(i);
  if (!missing.empty())
    throw std::runtime_error(fmt::format("merge: {} of {} work items are missing (first: item {}): run every shard first", missing.size(),
                                         plan->items, missing.front()));
  std::vector<std::string> damaged;
  for (std::size_t i = 0; i < plan->items; ++i)
    if (const ItemCheck c = check_item(*plan, owner[i], i); !c.problem.empty()) damaged.push_back(owner[i].string() + "/" + c.problem);
  refuse_damaged(out, Assembly{{}, damaged, {}}, "Run the shard again with --resume, then merge.");
  return {std::move(plan), std::move(owner)};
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

  const FolderState state = check_output_folder(out, "--out");
  if (o.resume && state == FolderState::old_run)
    throw std::runtime_error("--resume: " + out.string() + " was written by an imubench before run.json: run it again without --resume");
  fs::create_directories(out);
  const FolderLock lock(out, true);
  remove_temporaries(out);
  const std::string resolved = resolved_toml(*plan);
  const RunBinding binding = binding_of(*plan, config_path, resolved, o.shard_k, o.shard_n);
  prepare_folder(*plan, out, binding, o.resume && state == FolderState::run);
  write_binding(out, binding);
  write_file_atomic(out / "config.toml", plan->cfg.text);
  write_file_atomic(out / "config.resolved.toml", "# resolved configuration of " + config_path + "\n" + resolved);
  write_file_atomic(out / "grid.csv", grid_csv(plan->cfg));

  const auto t_prepare = std::chrono::steady_clock::now();
  run_stages(*plan, StudyStage::At::before_items, out);
  RunTimes times;
  times.prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prepare).count();

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan->items; ++i) {
    std::error_code ec;
    if (!binding.holds(i) || fs::exists(item_file(out, i), ec)) continue;
    todo.push_back(i);
  }
  const std::vector<double> seconds = run_items(*plan, out, todo, o);
  for (std::size_t a = 0; a < plan->cfg.algorithms.size(); ++a) times.algorithm_s.emplace_back(plan->cfg.algorithms[a].label, seconds[a]);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_manifest(out, *plan, config_path, todo.size(), o.shard_k, o.shard_n, wall, times);
  const Assembly a = check_items(*plan, out);
  refuse_damaged(out, a, "Run again with --resume to recompute them.");
  if (a.missing.empty()) {
    write_file_atomic(out / "trials.csv", a.trials);
    finish_run(*plan, out);
  }
  return out.string();
}

void merge_runs(const std::vector<std::string>& dirs, const std::string& out_s) {
  if (dirs.empty()) throw std::invalid_argument("merge: give at least one run folder");
  const fs::path out = out_s;
  check_output_folder(out, "merge --out");         // refuses a symlink, a file, a folder that holds no run
  std::vector<std::unique_ptr<FolderLock>> locks;  // no shard may be written while it is merged
  for (const auto& d : dirs) locks.push_back(std::make_unique<FolderLock>(d, false));
  RunBinding first = binding_or_refuse(dirs.front(), "merge");
  const auto [plan, owner] = check_merge_inputs(dirs, out, first);

  // Everything is built in a staging folder beside the output and swapped in when complete.
  const fs::path staging = out.parent_path() / fmt::format(".{}.merge.tmp{}", out.filename().string(), static_cast<long>(::getpid()));
  fs::remove_all(staging);
  try {
    fs::create_directories(staging / "items");
    fs::create_directories(staging / "counts");
    for (std::size_t i = 0; i < plan->items; ++i) {
      fs::copy_file(item_file(owner[i], i), item_file(staging, i));
      fs::copy_file(counts_file(owner[i], i), counts_file(staging, i));
    }
    for (const char* f : {"config.toml", "config.resolved.toml", "grid.csv"})
      write_file_atomic(staging / f, read_file(fs::path(dirs.front()) / f));
    first.shard_k = first.shard_n = 1;
    write_binding(staging, first);
    double wall = 0, peak = 0;  // the shards' summed wall time, their largest peak memory
    for (const auto& d : dirs) {
      const auto shard = nlohmann::json::parse(read_file(fs::path(d) / "manifest.json"));
      wall += shard.at("wall_time_s").get<double>();
      peak = std::max(peak, shard.value("peak_rss_mib", 0.0));
    }
    auto m = nlohmann::json::parse(read_file(fs::path(dirs.front()) / "manifest.json"));
    m["wall_time_s"] = wall;
    m["peak_rss_mib"] = peak;
    m["merged_from"] = dirs;
    m["shard"] = "merged";
    write_file_atomic(staging / "manifest.json", m.dump(2) + "\n");
    report_run(staging.string());
    commit_folder(staging, out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
}

void report_run(const std::string& dir_s) {
  const fs::path dir = dir_s;
  const FolderLock lock(dir, true);
  remove_temporaries(dir);
  const RunBinding b = binding_or_refuse(dir, "report");
  const std::unique_ptr<const Plan> plan = plan_of_run(dir, b, "report");
  const Assembly a = check_items(*plan, dir);
  refuse_damaged(dir, a, "Run `imubench run CONFIG --out " + dir.string() + " --resume` to recompute them.");
  if (!a.missing.empty())
    throw std::runtime_error(fmt::format("{}: the run is incomplete: {} of {} work items are missing (first: item {})", dir.string(),
                                         a.missing.size(), plan->items, a.missing.front()));
  write_file_atomic(dir / "trials.csv", a.trials);
  run_stages(*plan, StudyStage::At::before_items, dir);  // deterministic: the same common thresholds as the run
  finish_run(*plan, dir);
}

}  // namespace imubench::engine
