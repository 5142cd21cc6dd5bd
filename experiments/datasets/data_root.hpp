// Where the real recordings live: the workspace's data root ($IMUBENCH_DATA, else the workspace
// file's `data_root`; experiments/workspace/workspace.hpp).
#pragma once

#include <filesystem>
#include <string>

namespace imubench::datasets {

/// The configured data root (it may not exist).
std::filesystem::path data_root();
/// The data root, or throws std::runtime_error saying what is missing and how to set it.
std::filesystem::path require_data_root(const std::string& what);
/// A file under the data root; throws naming the full path when it does not exist.
std::filesystem::path require_data_file(const std::filesystem::path& relative);

}  // namespace imubench::datasets
