#include "experiments/engine/added_row.hpp"

#include <fmt/format.h>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/engine/files.hpp"
#include "experiments/engine/manifest.hpp"
#include "experiments/workspace/workspace.hpp"

namespace fs = std::filesystem;

namespace imubench::engine {

namespace {

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// A command-line value as TOML: true/false, integers, reals (always with a point or exponent, so a
/// real stays real), else a string.
std::string toml_value(const std::string& text) {
  const ParamValue v = parse_param_text(text);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) {
    std::string s = fmt::format("{}", *d);
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
  }
  return toml_string(std::get<std::string>(v));
}

std::pair<std::string, std::string> key_value(const std::string& flag, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument(fmt::format("{} '{}': expected NAME=VALUE", flag, text));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  for (auto at = s.find(sep); at != std::string::npos; at = s.find(sep, pos)) {
    out.push_back(s.substr(pos, at - pos));
    pos = at + 1;
  }
  out.push_back(s.substr(pos));
  return out;
}

/// One --grid axis as TOML: k = [v, ...] or k = { linspace = [a, b, n] } (logspace, range alike).
std::string grid_axis(const std::string& text) {
  const auto [k, spec] = key_value("--grid", text);
  for (const char* kind : {"linspace", "logspace", "range"}) {
    const std::string prefix = std::string(kind) + ":";
    if (spec.rfind(prefix, 0) != 0) continue;
    const auto parts = split(spec.substr(prefix.size()), ':');
    if (parts.size() != 3)
      throw std::invalid_argument(
          fmt::format("--grid '{}': {} needs three numbers a:b:{}", text, kind, std::string(kind) == "range" ? "step" : "n"));
    return fmt::format("{} = {{ {} = [{}, {}, {}] }}", k, kind, toml_value(parts[0]), toml_value(parts[1]), toml_value(parts[2]));
  }
  std::string values;
  for (const auto& v : split(spec, ',')) values += (values.empty() ? "" : ", ") + toml_value(v);
  return fmt::format("{} = [{}]", k, values);
}

std::string folder_safe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return s;
}

/// The base run must hold this config's text, run with the same quick flag and trial count.
void check_base(const fs::path& base, const std::string& text, const ExperimentConfig& cfg) {
  if (!fs::exists(base / "manifest.json") || !fs::exists(base / "config.toml"))
    throw std::invalid_argument(fmt::format("--with: {} is not a run folder (run the config first, or give --base DIR)", base.string()));
  if (read_file(base / "config.toml") != text)
    throw std::invalid_argument(
        fmt::format("--with: the base run {} ran another text of {} (rerun it, or give --base DIR)", base.string(), cfg.path));
  const auto m = nlohmann::json::parse(read_file(base / "manifest.json"));
  if (m.at("quick").get<bool>() != cfg.quick)
    throw std::invalid_argument(fmt::format("--with: the base run {} is a {} run; this one is {}", base.string(),
                                            m.at("quick").get<bool>() ? "--quick" : "full", cfg.quick ? "--quick" : "full"));
  if (m.at("trials").get<std::size_t>() != cfg.trials)
    throw std::invalid_argument(fmt::format("--with: the base run {} has {} trials, this one {} (same --trials as the base)", base.string(),
                                            m.at("trials").get<std::size_t>(), cfg.trials));
  for (std::size_t i = 0; i < m.at("work_items").get<std::size_t>(); ++i)
    for (const auto& f : {fmt::format("items/{:06d}.csv", i), fmt::format("counts/{:06d}.bin", i)})
      if (!fs::exists(base / f))
        throw std::invalid_argument(fmt::format("--with: the base run {} is incomplete (no {})", base.string(), f));
}

}  // namespace

std::string config_with_row(const std::string& text, const AddedRow& row, const std::string& base_note) {
  const std::string label = row.label.empty() ? row.name : row.label;
  std::string block =
      fmt::format("\n# ---- row added by `imubench run --with {}` on the work items of {}\n[[algorithm]]\nname = {}\nlabel = {}\n",
                  row.name, base_note, toml_string(row.name), toml_string(label));
  block += "in_every_table = true\n";
  if (!row.params.empty()) {
    std::string ps;
    for (const auto& p : row.params) {
      const auto [k, v] = key_value("--param", p);
      ps += (ps.empty() ? "" : ", ") + k + " = " + toml_value(v);
    }
    block += "params = { " + ps + " }\n";
  }
  if (!row.grid.empty()) {
    std::string axes;
    for (const auto& g : row.grid) axes += (axes.empty() ? "" : ", ") + grid_axis(g);
    block += "grid = { " + axes + " }\n";
  }
  if (!row.tuner.empty()) {
    std::string names, bounds;
    for (const auto& t : row.tune) {
      const auto eq = t.find('=');
      const std::string k = t.substr(0, eq);
      names += (names.empty() ? "" : ", ") + toml_string(k);
      if (eq == std::string::npos) continue;
      const auto lohi = split(t.substr(eq + 1), ':');
      if (lohi.size() != 2) throw std::invalid_argument(fmt::format("--tune '{}': expected NAME=LO:HI or NAME", t));
      bounds += fmt::format("{}{} = [{}, {}]", bounds.empty() ? "" : ", ", k, toml_value(lohi[0]), toml_value(lohi[1]));
    }
    block += fmt::format("tuner = {}\ntune = [{}]\n", toml_string(row.tuner), names);
    if (!bounds.empty()) block += "bounds = { " + bounds + " }\n";
  } else if (!row.tune.empty()) {
    throw std::invalid_argument("--tune needs --tuner (a continuous tuner: imubench list tuners)");
  }
  return text + block;
}

std::string run_with_row(const std::string& config_path, const AddedRow& row, RunOptions o) {
  if (o.shard_n != 1 || o.resume) throw std::invalid_argument("--with runs the whole added row at once (no --shard or --resume)");
  LoadOptions lo;
  lo.quick = o.quick;
  lo.trials = o.trials;
  const ExperimentConfig base_cfg = load_config(config_path, lo);
  const fs::path base = row.base.empty() ? Workspace::current().run_dir(base_cfg.name, o.quick) : fs::path(row.base);
  check_base(base, base_cfg.text, base_cfg);
  const std::string label = row.label.empty() ? row.name : row.label;
  o.config_text = config_with_row(base_cfg.text, row, fmt::format("{} (run {})", display_path(base.string()), manifest_id(base)));
  try {
    parse_config(o.config_text, config_path, lo);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("--with {}: {}", row.name, e.what()));
  }
  o.reuse_items = base.string();
  o.reuse_from_entry = base_cfg.algorithms.size();
  if (o.out.empty()) o.out = base.string() + "_with_" + folder_safe(label);
  return run_experiment(config_path, o);
}

}  // namespace imubench::engine
