// Where a user's inputs and outputs live, resolved at run time — nothing about the source tree is
// compiled into the binary, so an installed imubench works on any folder laid out like this one.
//
//   root         the folder holding `imubench-workspace.toml` (the repository's root is one): the
//                nearest ancestor of the config file, else of the working directory; else the
//                working directory. $IMUBENCH_WORKSPACE overrides.
//   data root    $IMUBENCH_DATA, else the workspace file's `data_root` (relative to root).
//   reference    root/<reference> (the thesis's published tables, inputs of the tables).
//   runs         root/<results>/runs, or root/<results>/quick/runs for --quick runs.
//   published    root/<results> (where scripts/reproduce.sh publishes tables and figures).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace imubench {

struct Workspace {
  std::filesystem::path root;
  std::optional<std::filesystem::path> data_root;  ///< none: no data root configured
  std::filesystem::path reference;                 ///< thesis tables: reference / "thesis" / STEM.csv
  std::filesystem::path results;

  std::filesystem::path runs(bool quick) const { return quick ? results / "quick" / "runs" : results / "runs"; }
  /// The default folder of a run of config `name`.
  std::filesystem::path run_dir(const std::string& name, bool quick) const { return runs(quick) / name; }

  /// The workspace of `anchor` (a config file or a folder; empty: the working directory).
  /// Throws std::runtime_error naming the workspace file when it cannot be read.
  static Workspace discover(const std::filesystem::path& anchor = {});
  /// The process's workspace: the one installed last (the CLI installs the workspace of the config
  /// it runs, before any thread starts), else the working directory's, resolved on first use.
  static const Workspace& current();
  static void install(Workspace ws);
};

/// The name of the file that marks a workspace's root.
inline constexpr const char* kWorkspaceFile = "imubench-workspace.toml";

/// A path as committed tables print it: relative to the workspace root when inside it (no
/// machine-specific prefix), else unchanged.
std::string display_path(const std::string& path, const Workspace& ws);

}  // namespace imubench
