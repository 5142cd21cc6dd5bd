#include "support/test_support.hpp"

#include <cstdlib>

#include "experiments/datasets/data_root.hpp"

namespace imubench::test {

std::filesystem::path data_root() {
  const auto root = datasets::data_root();
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) return {};
  return root;
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace imubench::test
