#include "experiments/engine/coverage_thresholds.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <toml++/toml.h>

namespace imubench::engine {

std::string published_coverage_thresholds_path(const Workspace& ws) {
  return (ws.results / "thesis" / "calib_coverage_thresholds.toml").string();
}

std::vector<std::pair<double, double>> load_coverage_thresholds(const std::string& path) {
  std::vector<std::pair<double, double>> out;
  if (!std::filesystem::exists(path)) return out;
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path + ": " + std::string(e.description()));
  }
  const toml::array* b = t["bucket"].as_array();
  if (b == nullptr) throw std::runtime_error(path + ": expected [[bucket]] tables (n, threshold)");
  for (const auto& e : *b) {
    const toml::table* r = e.as_table();
    const auto n = r ? r->get("n") : nullptr;
    const auto thr = r ? r->get("threshold") : nullptr;
    if (!n || !thr || !n->is_number() || !thr->is_number())
      throw std::runtime_error(path + ": every [[bucket]] needs numbers n and threshold");
    const double nv = n->value<double>().value_or(0.0), tv = thr->value<double>().value_or(0.0);
    if (!(nv >= 1.0) || !(tv > 0.0)) throw std::runtime_error(path + ": bucket n must be >= 1 and threshold > 0");
    out.emplace_back(nv, tv);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace imubench::engine
