// A run folder's integrity (docs/results-format.md, "Integrity"): what the folder is bound to
// (run.json: the config's hashes, quick, trials, the shard), one writer at a time (an flock on
// DIR/.lock), work items that prove themselves whole (an end line with their row count and hashes),
// and the checks that keep a row that does not belong to the plan out of the summary.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace imubench::engine {

struct Plan;

/// What a run folder holds the results of. A resumed run, a report and a merge must match it field
/// by field; the shard says which work items the folder may hold.
struct RunBinding {
  std::string name, config;   ///< the config's name and the path it was run from (not compared)
  std::string config_hash;    ///< FNV-1a of the config's text
  std::string resolved_hash;  ///< of the resolved source and tuner spaces (what the binary made of the text)
  std::string items_hash;     ///< of every work item's cell label and recording id, in item order
  bool quick = false;
  std::size_t trials = 0, work_items = 0;
  std::uint64_t master_seed = 0;
  std::size_t shard_k = 1, shard_n = 1;
  bool holds(std::size_t item) const { return item % shard_n + 1 == shard_k; }
  std::string shard() const { return std::to_string(shard_k) + "/" + std::to_string(shard_n); }
};

/// The binding of a plan run as shard k/N; `resolved` is config.resolved.toml's body.
RunBinding binding_of(const Plan& plan, const std::string& config_path, const std::string& resolved, std::size_t k, std::size_t n);
/// DIR/run.json, or nullopt when the folder has none. Throws naming the file when it is not one.
std::optional<RunBinding> read_binding(const std::filesystem::path& dir);
void write_binding(const std::filesystem::path& dir, const RunBinding& b);
/// Empty when `now` gives the same results as `folder` (shards aside), else the first difference.
std::string binding_mismatch(const RunBinding& folder, const RunBinding& now);

/// An advisory lock (flock) on DIR/.lock, held while the object lives: exclusive for a writer (run,
/// report, the target of a merge), shared for a reader (the inputs of a merge). Throws naming the
/// folder and the writer's pid when another process holds it.
class FolderLock {
 public:
  FolderLock(const std::filesystem::path& dir, bool exclusive);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// What an output path holds: nothing yet, an empty folder, a run folder (run.json), a run folder of
/// an imubench before run.json (a manifest.json with a config hash).
enum class FolderState { absent, empty, run, old_run };
/// The state of `out`, refusing an empty path, a symlink, anything but a folder, and a folder that
/// holds files but no run (what: the option, for messages).
FolderState check_output_folder(const std::filesystem::path& out, const std::string& what);
/// Removes every entry of a run folder but its lock (a run replaces the run it finds).
void clear_run_folder(const std::filesystem::path& dir);
/// Removes the temporaries (*.tmpPID) a killed writer left in a run folder; the caller holds the lock.
void remove_temporaries(const std::filesystem::path& dir);

std::filesystem::path item_file(const std::filesystem::path& dir, std::size_t item);
std::filesystem::path counts_file(const std::filesystem::path& dir, std::size_t item);
/// An item file's text: its rows, then the end line that proves it whole (row count, hashes of the
/// rows and of the counts sidecar).
std::string item_text(std::size_t item, const std::string& rows, const std::string& counts);
/// The work items with a file in DIR/items (other names ignored), ascending.
std::vector<std::size_t> items_present(const std::filesystem::path& dir);

/// The outcome of checking one work item's files.
struct ItemCheck {
  std::string problem;  ///< empty: whole and consistent with the plan
  std::string rows;     ///< its trials.csv rows (when whole)
};
/// Checks work item i of a run folder: both files exist, the end line is there and names the item,
/// the row count and both hashes match, and every row belongs to the plan (TrialRows).
ItemCheck check_item(const Plan& plan, const std::filesystem::path& dir, std::size_t item);

/// The rows of trials.csv (or of an item file) checked against the plan, so that a row that does not
/// belong to it is named and never reaches the summary (summary.cpp's reader calls it).
class TrialRows {
 public:
  explicit TrialRows(const Plan& plan);
  /// Throws unless the header is trials.csv's (execute.hpp trials_header).
  void header(const std::vector<std::string>& header, const std::string& origin) const;
  /// Throws "WHERE: ..." unless the row's item is a work item of the plan with the item's cell, cell
  /// label, trial, recording and data seed; its label an entry that runs on that cell, with its
  /// algorithm; its stage known and its grid cell one of the entry's; its value a number or nan.
  void row(const std::vector<std::string>& row, const std::string& where);
  /// Throws unless every work item (or only `item`) has rows of every entry that runs on its cell:
  /// each grid cell (in a compact study at least one) and the tuned row of a tuned entry.
  void complete(const std::string& origin, std::optional<std::size_t> item = std::nullopt) const;

 private:
  struct Seen {
    std::vector<bool> grid;
    bool any_grid = false, tuned = false;
  };
  const Plan& plan_;
  std::map<std::string, std::size_t> by_label_;
  std::map<std::size_t, std::vector<Seen>> seen_;  // item -> per entry
};

}  // namespace imubench::engine
