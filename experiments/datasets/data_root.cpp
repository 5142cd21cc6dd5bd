#include "experiments/datasets/data_root.hpp"

#include <stdexcept>

#include "experiments/workspace/workspace.hpp"

namespace imubench::datasets {

std::filesystem::path data_root() { return Workspace::current().data_root.value_or(std::filesystem::path()); }

std::filesystem::path require_data_root(const std::string& what) {
  const auto root = data_root();
  std::error_code ec;
  if (root.empty())
    throw std::runtime_error(what + " needs a data root: set IMUBENCH_DATA to the folder holding the shared recordings (or data_root in " +
                             (Workspace::current().root / kWorkspaceFile).string() + ")");
  if (!std::filesystem::is_directory(root, ec))
    throw std::runtime_error(what + " needs the data root " + root.string() +
                             ", which does not exist (set IMUBENCH_DATA to the folder holding the shared recordings)");
  return root;
}

std::filesystem::path require_data_file(const std::filesystem::path& relative) {
  const auto root = require_data_root(relative.string());
  const auto path = root / relative;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path.string() + ": file not found in the data root");
  return path;
}

}  // namespace imubench::datasets
