#include "experiments/engine/run_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "experiments/engine/csv.hpp"
#include "experiments/engine/execute.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/seeds.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

constexpr const char* kFormat = "imubench run folder 1";
constexpr const char* kEndLine = "# imubench item ";

std::string item_name(std::size_t item) { return fmt::format("{:06d}", item); }

/// A plain decimal number filling the whole text (no sign, no space), else nullopt.
std::optional<std::uint64_t> whole_number(const std::string& s) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

bool is_number_text(const std::string& s) {
  if (s == "nan" || s == "inf" || s == "-inf") return true;
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool pid_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

// ---- binding

RunBinding binding_of(const Plan& plan, const std::string& config_path, const std::string& resolved, std::size_t k, std::size_t n) {
  RunBinding b;
  b.name = plan.cfg.name;
  b.config = config_path;
  b.config_hash = hash_hex(plan.cfg.text);
  b.resolved_hash = hash_hex(resolved);
  std::string ids;
  for (std::size_t i = 0; i < plan.items; ++i)
    ids += plan.cfg.cells[i / plan.trials].label + "\x1f" + plan.source->trial_id(i % plan.trials) + "\n";
  b.items_hash = hash_hex(ids);
  b.quick = plan.cfg.quick;
  b.trials = plan.trials;
  b.work_items = plan.items;
  b.master_seed = plan.cfg.master_seed;
  b.shard_k = k;
  b.shard_n = n;
  return b;
}

std::optional<RunBinding> read_binding(const fs::path& dir) {
  const fs::path f = dir / "run.json";
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(f, ec))) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(read_file(f));
    if (j.at("format").get<std::string>() != kFormat) throw std::runtime_error("format is not '" + std::string(kFormat) + "'");
    RunBinding b;
    b.name = j.at("name").get<std::string>();
    b.config = j.at("config").get<std::string>();
    b.config_hash = j.at("config_hash").get<std::string>();
    b.resolved_hash = j.at("resolved_hash").get<std::string>();
    b.items_hash = j.at("items_hash").get<std::string>();
    b.quick = j.at("quick").get<bool>();
    b.trials = j.at("trials").get<std::size_t>();
    b.work_items = j.at("work_items").get<std::size_t>();
    b.master_seed = j.at("master_seed").get<std::uint64_t>();
    b.shard_k = j.at("shard_k").get<std::size_t>();
    b.shard_n = j.at("shard_n").get<std::size_t>();
    if (b.shard_n < 1 || b.shard_k < 1 || b.shard_k > b.shard_n) throw std::runtime_error("shard " + b.shard() + " is not 1 <= k <= N");
    if (b.trials < 1 || b.work_items % b.trials != 0) throw std::runtime_error("trials and work_items disagree");
    return b;
  } catch (const std::exception& e) {
    throw std::runtime_error(f.string() + ": not a run binding written by imubench (" + e.what() + ")");
  }
}

void write_binding(const fs::path& dir, const RunBinding& b) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["name"] = b.name;
  j["config"] = b.config;
  j["config_hash"] = b.config_hash;
  j["resolved_hash"] = b.resolved_hash;
  j["items_hash"] = b.items_hash;
  j["quick"] = b.quick;
  j["trials"] = b.trials;
  j["work_items"] = b.work_items;
  j["master_seed"] = b.master_seed;
  j["shard_k"] = b.shard_k;
  j["shard_n"] = b.shard_n;
  write_file_atomic(dir / "run.json", j.dump(2) + "\n");
}

std::string binding_mismatch(const RunBinding& f, const RunBinding& now) {
  if (f.name != now.name || f.config_hash != now.config_hash)
    return fmt::format("it holds a run of config '{}' (hash {}), not of '{}' (hash {})", f.name, f.config_hash, now.name, now.config_hash);
  if (f.quick != now.quick) return fmt::format("it was run {} --quick", f.quick ? "with" : "without");
  if (f.trials != now.trials) return fmt::format("it was run with {} trials, not {} (--trials)", f.trials, now.trials);
  if (f.master_seed != now.master_seed) return fmt::format("its master seed is {}, not {}", f.master_seed, now.master_seed);
  if (f.work_items != now.work_items || f.items_hash != now.items_hash)
    return fmt::format("its {} work items are not these {} (source cells or recordings differ)", f.work_items, now.work_items);
  if (f.resolved_hash != now.resolved_hash)
    return "its resolved config (source keys, presets, tuner spaces) differs from what this imubench resolves: the binary changed";
  return {};
}

// ---- lock

FolderLock::FolderLock(const fs::path& dir, bool exclusive) {
  const fs::path f = dir / ".lock";
  fd_ = ::open(f.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot open the folder's lock ({})", f.string(), std::strerror(errno)));
  if (::flock(fd_, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    const std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?";
    if (err == EWOULDBLOCK)
      throw std::runtime_error(fmt::format("{} is in use by another imubench process (pid {}): wait for it, or give another folder",
                                           dir.string(), pid.substr(0, pid.find('\n'))));
    throw std::runtime_error(fmt::format("{}: cannot lock ({})", f.string(), std::strerror(err)));
  }
  if (exclusive) {
    const std::string pid = std::to_string(static_cast<long>(::getpid())) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      // the pid is only for the message of a process that finds the folder busy
    }
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

// ---- the output folder

FolderState check_output_folder(const fs::path& out, const std::string& what) {
  if (out.empty()) throw std::invalid_argument(what + " is empty: give a folder");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (!fs::exists(st)) return FolderState::absent;
  if (fs::is_symlink(st)) throw std::runtime_error(fmt::format("{} {} is a symlink: give the folder itself", what, out.string()));
  if (!fs::is_directory(st)) throw std::runtime_error(fmt::format("{} {} exists and is not a folder", what, out.string()));
  if (read_binding(out)) return FolderState::run;
  bool empty = true;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != ".lock") empty = false;
  if (empty) return FolderState::empty;
  try {
    const auto m = nlohmann::json::parse(read_file(out / "manifest.json"));
    if (m.contains("config_hash") && m.contains("work_items")) return FolderState::old_run;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(
      fmt::format("{} {} holds files but no imubench run (no run.json): give an empty or new folder", what, out.string()));
}

void clear_run_folder(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".lock") fs::remove_all(e.path());
}

void remove_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto pos = name.rfind(".tmp");
    if (pos == std::string::npos || !it->is_regular_file()) continue;
    const auto pid = whole_number(name.substr(pos + 4));
    if (pid && !(static_cast<long>(*pid) == static_cast<long>(::getpid())) && !pid_alive(static_cast<long>(*pid))) fs::remove(it->path());
  }
}

// ---- work items

fs::path item_file(const fs::path& dir, std::size_t i) { return dir / "items" / (item_name(i) + ".csv"); }
fs::path counts_file(const fs::path& dir, std::size_t i) { return dir / "counts" / (item_name(i) + ".bin"); }

namespace {

std::string end_line(std::size_t item, const std::string& rows, const std::string& counts) {
  const auto n = std::count(rows.begin(), rows.end(), '\n');
  return fmt::format("{}{}: {} rows, rows {}, counts {}", kEndLine, item_name(item), n, hash_hex(rows), hash_hex(counts));
}

}  // namespace

std::string item_text(std::size_t item, const std::string& rows, const std::string& counts) {
  return rows + end_line(item, rows, counts) + "\n";
}

std::vector<std::size_t> items_present(const fs::path& dir) {
  std::vector<std::size_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "items", ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".csv" || p.stem().string().size() != 6) continue;
    if (const auto i = whole_number(p.stem().string())) out.push_back(*i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The rows of one item file checked against the plan (TrialRows): "" or the first problem.
std::string check_item_rows(const Plan& plan, const std::string& rows, std::size_t item, const std::string& name) {
  try {
    const CsvTable t = parse_csv(csv_line(trials_header()) + rows, name);
    TrialRows check(plan);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
      const std::string where = fmt::format("{}:{}", name, k + 1);
      if (t.rows[k][0] != std::to_string(item)) return fmt::format("{}: a row of item '{}' in item {}'s file", where, t.rows[k][0], item);
      check.row(t.rows[k], where);
    }
    check.complete(name, item);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

ItemCheck check_item(const Plan& plan, const fs::path& dir, std::size_t item) {
  const std::string name = "items/" + item_name(item) + ".csv";
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(item_file(dir, item), ec))) return {name + ": missing (or not a regular file)", {}};
  const std::string text = read_file(item_file(dir, item));
  if (text.empty()) return {name + ": empty", {}};
  if (text.back() != '\n') return {name + ": truncated (its last line has no end)", {}};
  const auto nl = text.size() < 2 ? std::string::npos : text.rfind('\n', text.size() - 2);
  const std::size_t start = nl == std::string::npos ? 0 : nl + 1;
  const std::string end = text.substr(start, text.size() - 1 - start);
  std::string rows = text.substr(0, start);
  if (end.rfind(kEndLine, 0) != 0) return {name + ": no end line (truncated, or written by an imubench before run.json)", {}};
  if (end.rfind(kEndLine + item_name(item) + ": ", 0) != 0) return {name + ": its end line names another item: " + end, {}};
  if (std::string why = check_item_rows(plan, rows, item, name); !why.empty()) return {std::move(why), {}};
  const fs::path cf = counts_file(dir, item);
  if (!fs::is_regular_file(fs::symlink_status(cf, ec)))
    return {name + ": its counts file counts/" + item_name(item) + ".bin is missing", {}};
  const std::string counts = read_file(cf);
  if (end != end_line(item, rows, counts)) {
    const auto n = std::count(rows.begin(), rows.end(), '\n');
    if (end.find(fmt::format(": {} rows, ", n)) == std::string::npos)
      return {fmt::format("{}: {} rows where its end line says otherwise (truncated or edited)", name, n), {}};
    if (end.find("rows " + hash_hex(rows) + ",") == std::string::npos)
      return {name + ": its rows do not match their hash (corrupted or edited)", {}};
    return {"counts/" + item_name(item) + ".bin: does not match the hash in " + name + " (corrupted or edited)", {}};
  }
  return {{}, std::move(rows)};
}

// ---- rows against the plan

TrialRows::TrialRows(const Plan& plan) : plan_(plan) {
  for (std::size_t a = 0; a < plan.cfg.algorithms.size(); ++a) by_label_[plan.cfg.algorithms[a].label] = a;
}

void TrialRows::header(const std::vector<std::string>& h, const std::string& origin) const {
  if (h != trials_header())
    throw std::runtime_error(fmt::format("{}:1: not a trials.csv header (expected {})", origin, fmt::join(trials_header(), ",")));
}

void TrialRows::row(const std::vector<std::string>& r, const std::string& where) {
  const auto bad = [&](const std::string& what) { return std::runtime_error(where + ": " + what + " (not a row of this run)"); };
  if (r.size() != trials_header().size()) throw bad(fmt::format("{} fields, not {}", r.size(), trials_header().size()));
  const auto number = [&](std::size_t col) {
    const auto v = whole_number(r[col]);
    if (!v) throw bad(fmt::format("{} '{}' is not a whole number", trials_header()[col], r[col]));
    return *v;
  };
  const std::uint64_t item = number(0), cell = number(1), trial = number(3), seed = number(5), g = number(9);
  if (item >= plan_.items) throw bad(fmt::format("item {} is not one of the {} work items", item, plan_.items));
  if (cell != item / plan_.trials) throw bad(fmt::format("cell {} is not item {}'s cell ({})", cell, item, item / plan_.trials));
  if (r[2] != plan_.cfg.cells[cell].label)
    throw bad(fmt::format("cell label '{}' is not cell {}'s ('{}')", r[2], cell, plan_.cfg.cells[cell].label));
  if (trial != item % plan_.trials) throw bad(fmt::format("trial {} is not item {}'s trial ({})", trial, item, item % plan_.trials));
  if (r[4] != plan_.source->trial_id(trial))
    throw bad(fmt::format("recording '{}' is not trial {}'s ('{}')", r[4], trial, plan_.source->trial_id(trial)));
  const std::uint64_t want_seed = plan_.cfg.source_kind == "synth" ? trial_seed(plan_.cfg.master_seed, cell, trial) : 0;
  if (seed != want_seed) throw bad(fmt::format("data seed {} is not item {}'s ({})", seed, item, want_seed));
  const auto it = by_label_.find(r[7]);
  if (it == by_label_.end()) throw bad("label '" + r[7] + "' is not an [[algorithm]] of the config");
  const AlgorithmEntry& e = plan_.cfg.algorithms[it->second];
  if (r[6] != e.name) throw bad(fmt::format("algorithm '{}' is not row {}'s ('{}')", r[6], e.label, e.name));
  if (!e.cells.empty() && std::find(e.cells.begin(), e.cells.end(), cell) == e.cells.end())
    throw bad(fmt::format("row {} does not run on cell {}", e.label, cell));
  const std::string& stage = r[8];
  if (stage != "grid" && stage != "tuned" && stage != "transfer") throw bad("stage '" + stage + "' is not grid, tuned or transfer");
  if (g >= e.grid_size()) throw bad(fmt::format("grid cell {} is not one of row {}'s {}", g, e.label, e.grid_size()));
  if (r[11].empty()) throw bad("the metric is empty");
  if (!is_number_text(r[12])) throw bad("value '" + r[12] + "' is not a number");
  const std::string& st = r[13];
  if (st != "ok" && st.rfind("warning:", 0) != 0 && st.rfind("failed:", 0) != 0)
    throw bad("status '" + st + "' is not ok, warning:… or failed:…");
  auto& seen = seen_[item];
  if (seen.empty()) seen.resize(plan_.cfg.algorithms.size());
  Seen& s = seen[it->second];
  if (stage == "grid") {
    if (s.grid.empty()) s.grid.assign(e.grid_size(), false);
    s.grid[g] = true;
    s.any_grid = true;
  } else if (stage == "tuned") {
    s.tuned = true;
  }
}

void TrialRows::complete(const std::string& origin, std::optional<std::size_t> only) const {
  const bool compact = plan_.study->compact_grid_rows();
  for (std::size_t item = only.value_or(0); item < (only ? *only + 1 : plan_.items); ++item) {
    const std::size_t cell = item / plan_.trials;
    const auto it = seen_.find(item);
    for (std::size_t a = 0; a < plan_.cfg.algorithms.size(); ++a) {
      const AlgorithmEntry& e = plan_.cfg.algorithms[a];
      if (!e.cells.empty() && std::find(e.cells.begin(), e.cells.end(), cell) == e.cells.end()) continue;
      const Seen* s = it == seen_.end() ? nullptr : &it->second[a];
      const auto missing = [&](const std::string& what) {
        return std::runtime_error(fmt::format("{}: work item {} has no {} of row {} (truncated or edited)", origin, item, what, e.label));
      };
      if (s == nullptr || !s->any_grid) throw missing("grid row");
      if (!compact)
        for (std::size_t g = 0; g < e.grid_size(); ++g)
          if (!s->grid[g]) throw missing(fmt::format("row for grid cell {}", g));
      if (e.tuner != "grid" && !s->tuned) throw missing("tuned row");
    }
  }
}

}  // namespace imubench::engine
