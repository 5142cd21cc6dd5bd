#include "experiments/datasets/dataset_util.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "experiments/datasets/data_root.hpp"

namespace imubench::datasets::detail {

std::filesystem::path dataset_dir(const std::string& relative) {
  const auto root = require_data_root("dataset folder " + relative);
  const auto dir = root / relative;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error(dir.string() + ": dataset folder not found in the data root");
  return dir;
}

std::vector<std::string> list_stems(const std::filesystem::path& dir, const std::string& suffix, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    if (!prefix.empty() && name.rfind(prefix, 0) != 0) continue;
    out.push_back(name.substr(0, name.size() - suffix.size()));
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw std::runtime_error(fmt::format("{}: no {}*{} files found", dir.string(), prefix, suffix));
  return out;
}

std::filesystem::path require_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path.string() + ": file not found");
  return path;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(require_file(path));
  if (!in) throw std::runtime_error(path.string() + ": cannot open file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: invalid JSON: {}", path.string(), e.what()));
  }
}

void require_id(const std::string& dataset, const std::vector<std::string>& ids, const std::string& id) {
  if (std::find(ids.begin(), ids.end(), id) != ids.end()) return;
  std::string known;
  for (const auto& i : ids) {
    if (!known.empty()) known += ", ";
    known += i;
  }
  throw std::invalid_argument(fmt::format("dataset {}: unknown recording \"{}\" (known: {})", dataset, id, known));
}

std::vector<Vec3> rows3(const MatMatrix& m, std::size_t first, double scale) {
  std::vector<Vec3> out(m.rows);
  for (std::size_t r = 0; r < m.rows; ++r) out[r] = Vec3(m(r, first), m(r, first + 1), m(r, first + 2)) * scale;
  return out;
}

std::vector<double> uniform_times(std::size_t n, double fs_hz) {
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) / fs_hz;
  return t;
}

}  // namespace imubench::datasets::detail
