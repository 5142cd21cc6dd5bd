// `imubench synth CONFIG --out FILE.csv [--cell I] [--trial I]`: one synthesized trial with every
// truth column, seeded exactly as the engine seeds that (cell, trial) of the config.
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "experiments/cli/commands.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/files.hpp"
#include "experiments/engine/seeds.hpp"
#include "synth/synth.hpp"
#include "synth/synth_csv.hpp"

namespace imubench::cli {

int cmd_synth(const SynthArgs& a) {
  // A full experiment config (with study and algorithms) or a bare [source] + [synth] file.
  const std::string text = engine::read_file(a.config);
  toml::table root;
  try {
    root = toml::parse(text, a.config);
  } catch (const toml::parse_error& e) {
    throw engine::ConfigError(fmt::format("{}:{}: TOML syntax error: {}", a.config, e.source().begin.line, e.description()));
  }
  std::vector<engine::SourceCell> cells;
  std::uint64_t master = 0;
  if (root.contains("study")) {
    const auto cfg = engine::parse_config(text, a.config);
    cells = cfg.cells;
    master = cfg.master_seed;
  } else {
    const toml::table* src = root["source"].as_table();
    if (src == nullptr) throw engine::ConfigError(a.config + ": source: required table is missing");
    const toml::table* syn = root["synth"].as_table();
    cells.push_back({"", *src, syn ? *syn : toml::table{}});
    if (const auto* m = root.get("master_seed"); m && m->is_integer()) master = static_cast<std::uint64_t>(*m->value<std::int64_t>());
  }
  if (a.cell >= cells.size()) throw std::invalid_argument(fmt::format("--cell {}: the config has {} source cell(s)", a.cell, cells.size()));
  const auto scenario = synth::Scenario::from_toml(cells[a.cell].source, &cells[a.cell].synth, a.config);
  const std::uint64_t cell_seed = engine::derive(master, a.cell);
  const std::uint64_t trial_seed = engine::derive(cell_seed, a.trial);
  const synth::SynthResult r = scenario.generate(trial_seed, cell_seed);
  std::ostringstream csv, side;
  synth::write_synth_csv(csv, r);
  synth::write_synth_sidecar(side, r, scenario, trial_seed, cell_seed);
  std::filesystem::path json = a.out;
  json.replace_extension(".json");
  engine::write_file_atomic(a.out, csv.str());
  engine::write_file_atomic(json, side.str());
  return 0;
}

}  // namespace imubench::cli
