#include "experiments/engine/manifest.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <Eigen/Core>
#include <ceres/version.h>
#include <cstdio>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "experiments/engine/files.hpp"
#include "experiments/engine/plan.hpp"

namespace imubench::engine {

std::string git_sha(const std::filesystem::path& dir) {
  const std::string cmd = "git -C '" + dir.string() + "' rev-parse HEAD 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return "unknown";
  char buf[64] = {0};
  std::string s = std::fgets(buf, sizeof buf, p) ? std::string(buf) : "";
  ::pclose(p);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

double peak_rss_mib() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: ru_maxrss in KiB
}

void write_manifest(const std::filesystem::path& out, const Plan& plan, const std::string& config_path, std::size_t items_run,
                    std::size_t shard_k, std::size_t shard_n, double wall_s, const RunTimes& times) {
  const ExperimentConfig& cfg = plan.cfg;
  nlohmann::json m;
  m["name"] = cfg.name;
  m["config"] = config_path;
  m["config_hash"] = hash_hex(cfg.text);
  m["study"] = cfg.study;
  m["quick"] = cfg.quick;
  m["trials"] = plan.trials;
  m["master_seed"] = cfg.master_seed;
  m["work_items"] = plan.items;
  m["items_run_now"] = items_run;
  m["shard"] = fmt::format("{}/{}", shard_k, shard_n);
  m["threads"] = omp_get_max_threads();
  m["wall_time_s"] = wall_s;
  m["prepare_time_s"] = times.prepare_s;
  m["peak_rss_mib"] = peak_rss_mib();
  nlohmann::json by = nlohmann::json::object();
  for (const auto& [label, sec] : times.algorithm_s) by[label] = by.value(label, 0.0) + sec;
  m["algorithm_thread_time_s"] = by;
  nlohmann::json needs = nlohmann::json::object();  // the runs consumed, by run id
  for (const auto& [name, dir] : plan.needs) needs[name] = manifest_id(dir);
  m["needs"] = needs;
  m["git_sha"] = git_sha(plan.workspace.root);
  m["compiler"] = IMUBENCH_COMPILER;
  m["flags"] = IMUBENCH_CXX_FLAGS;
  m["dependencies"] = {{"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
                       {"ceres", CERES_VERSION_STRING},
                       {"fmt", FMT_VERSION},
                       {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
                       {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                                     NLOHMANN_JSON_VERSION_PATCH)},
                       {"openmp", _OPENMP}};
  write_file_atomic(out / "manifest.json", m.dump(2) + "\n");
}

std::string manifest_id(const std::filesystem::path& run_dir) {
  const auto m = nlohmann::json::parse(read_file(run_dir / "manifest.json"));
  return hash_hex(m.value("config_hash", std::string()) + m.value("git_sha", std::string())).substr(0, 12);
}

}  // namespace imubench::engine
