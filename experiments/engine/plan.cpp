#include "experiments/engine/plan.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "algorithms/registry.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/tuners.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

const ParamSpec* spec_of(const AlgorithmEntry& e, const std::string& name) {
  if (const AlgorithmInfo* info = find_algorithm(e.name))
    for (const auto& s : info->params)
      if (s.name == name) return &s;
  return nullptr;
}

/// A tuned row's search space: which coordinates are searched in log10 (the one rule: tuners.hpp
/// log10_space; an integer parameter stays linear, it is rounded at every evaluation), and each
/// parameter's start when no grid point or earlier row gives one.
TunerSpace space_of(const AlgorithmEntry& e) {
  TunerSpace s;
  if (e.tuner == "grid") return s;
  for (std::size_t k = 0; k < e.tune.size(); ++k) {
    const ParamSpec* spec = spec_of(e, e.tune[k]);
    const bool integer = spec != nullptr && spec->type == ParamType::integer;
    s.integer.push_back(integer);
    s.log10.push_back(!tuner_is_unconstrained(e.tuner) && !integer && log10_space(e.bounds[k].first, e.bounds[k].second));
    double x0 = 0.5 * (e.bounds[k].first + e.bounds[k].second);
    if (spec != nullptr) {
      if (const auto* d = std::get_if<double>(&spec->default_value))
        x0 = *d;
      else if (const auto* i = std::get_if<std::int64_t>(&spec->default_value))
        x0 = static_cast<double>(*i);
    }
    s.fallback_start.push_back(x0);
  }
  return s;
}

/// `needs = [...]`: each a finished run (manifest.json and summary.csv) of the config of that name
/// in the workspace's runs folder of this run's kind (quick or full).
NeededRuns resolve_needs(const ExperimentConfig& cfg, const Workspace& ws) {
  NeededRuns out;
  for (const auto& name : cfg.needs) {
    const fs::path dir = ws.run_dir(name, cfg.quick);
    const fs::path manifest = dir / "manifest.json";
    std::error_code ec;
    if (!fs::is_regular_file(manifest, ec) || !fs::is_regular_file(dir / "summary.csv", ec))
      throw ConfigError(fmt::format("{}needs: '{}' has no finished run in {} (run the config named {}{} first)", cfg.needs_where, name,
                                    dir.string(), name, cfg.quick ? " with --quick" : ""));
    std::string ran;
    try {
      ran = nlohmann::json::parse(read_file(manifest)).at("name").get<std::string>();
    } catch (const std::exception& e) {
      throw ConfigError(fmt::format("{}needs: '{}': {} is not a run manifest ({})", cfg.needs_where, name, manifest.string(), e.what()));
    }
    if (ran != name) throw ConfigError(fmt::format("{}needs: '{}': {} holds a run of '{}'", cfg.needs_where, name, dir.string(), ran));
    out.emplace(name, dir);
  }
  return out;
}

}  // namespace

void run_stages(const Plan& plan, StudyStage::At at, const fs::path& dir) {
  for (const StudyStage& s : plan.study->stages())
    if (s.at == at) s.run(plan, dir);
}

std::unique_ptr<const Plan> make_plan(ExperimentConfig cfg, const Workspace& ws) {
  auto plan = std::make_unique<Plan>();
  plan->cfg = std::move(cfg);
  plan->workspace = ws;
  plan->needs = resolve_needs(plan->cfg, ws);
  plan->source = std::make_unique<Source>(plan->cfg);  // validates every source cell before any trial
  plan->study = make_study(plan->cfg, plan->needs);
  plan->metric = plan->cfg.metric.empty() ? plan->study->default_metric() : plan->cfg.metric;
  plan->maximize = plan->study->maximize(plan->metric);
  plan->trials = plan->source->trials();
  plan->items = plan->source->items();
  for (const auto& e : plan->cfg.algorithms) plan->spaces.push_back(space_of(e));
  for (const auto& t : plan->cfg.tables) {  // every reference table exists before the first trial
    std::error_code ec;
    const fs::path f = ws.reference / "thesis" / (t.reference + ".csv");
    if (!t.reference.empty() && !fs::is_regular_file(f, ec))
      throw ConfigError(t.reference_where + ": '" + t.reference + "' is not a reference table (" + f.string() + " does not exist)");
  }
  return plan;
}

}  // namespace imubench::engine
