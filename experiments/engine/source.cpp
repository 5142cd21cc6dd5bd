#include "experiments/engine/source.hpp"

#include <fmt/format.h>
#include <sstream>

#include "experiments/datasets/dataset.hpp"
#include "experiments/engine/seeds.hpp"
#include "synth/synth.hpp"

namespace imubench::engine {

struct Source::Impl {
  const ExperimentConfig* cfg = nullptr;
  std::vector<synth::Scenario> scenarios;  // one per cell (kind = synth)
  std::unique_ptr<datasets::Dataset> dataset;
  std::vector<std::string> recordings;
};

Source::Source(const ExperimentConfig& cfg) : impl_(std::make_unique<Impl>()) {
  impl_->cfg = &cfg;
  if (cfg.source_kind == "synth") {
    for (const auto& cell : cfg.cells) {
      try {
        impl_->scenarios.push_back(synth::Scenario::from_toml(cell.source, &cell.synth, cfg.path));
      } catch (const synth::ConfigError& e) {
        throw ConfigError(cell.label.empty() ? e.what() : std::string(e.what()) + " (source cell " + cell.label + ")");
      }
    }
    return;
  }
  try {
    impl_->dataset = datasets::make_dataset(cfg.dataset);
  } catch (const std::exception& e) {
    throw ConfigError(cfg.source_where + "source.dataset: " + e.what());
  }
  const auto all = impl_->dataset->recordings();
  if (cfg.recordings.empty()) impl_->recordings = all;
  for (const auto& r : cfg.recordings) {
    if (std::find(all.begin(), all.end(), r) == all.end()) {
      std::string known;
      for (const auto& a : all) known += (known.empty() ? "" : ", ") + a;
      throw ConfigError(cfg.source_where + "source.recordings: '" + r + "' is not a recording of " + cfg.dataset + " (known: " + known +
                        ")");
    }
    impl_->recordings.push_back(r);
  }
  if (impl_->recordings.empty()) throw ConfigError(cfg.source_where + "source: dataset " + cfg.dataset + " has no recordings");
  for (std::size_t i = 0; i < cfg.tables.size(); ++i)
    for (const auto& r : cfg.tables[i].recordings)
      if (std::find(all.begin(), all.end(), r) == all.end())
        throw ConfigError(fmt::format("{}table[{}].recordings: '{}' is not a recording of {}", cfg.source_where, i, r, cfg.dataset));
}

Source::~Source() = default;

std::size_t Source::cells() const { return impl_->cfg->cells.size(); }

std::size_t Source::trials() const {
  return impl_->dataset ? impl_->recordings.size() : impl_->cfg->trials;
}

std::string Source::trial_id(std::size_t trial) const {
  return impl_->dataset ? impl_->recordings[trial] : fmt::format("trial_{:04d}", trial);
}

SourceItem Source::load(std::size_t item) const {
  SourceItem s;
  s.item = item;
  s.cell = item / trials();
  s.trial = item % trials();
  s.id = trial_id(s.trial);
  if (impl_->dataset) {
    datasets::Recording r = impl_->dataset->load(s.id);
    s.sets.push_back(std::move(r.series));
    s.channels = std::move(r.channels);
    return s;
  }
  const std::uint64_t cell_seed = derive(impl_->cfg->master_seed, s.cell);
  s.data_seed = derive(cell_seed, s.trial);
  synth::SynthResult res = impl_->scenarios[s.cell].generate(s.data_seed, cell_seed);
  if (!res.sets.empty()) s.sets = std::move(res.sets);
  else s.sets.push_back(std::move(res.series));
  return s;
}

std::string Source::resolved_toml() const {
  std::ostringstream ss;
  if (impl_->dataset) {
    ss << "[source]\nkind = \"dataset\"\ndataset = \"" << impl_->cfg->dataset << "\"\nrecordings = [";
    for (std::size_t i = 0; i < impl_->recordings.size(); ++i) ss << (i ? ", " : "") << '"' << impl_->recordings[i] << '"';
    ss << "]\n";
    return ss.str();
  }
  for (std::size_t c = 0; c < impl_->scenarios.size(); ++c) {
    ss << "[[resolved_cell]]\nlabel = \"" << impl_->cfg->cells[c].label << "\"\n";
    toml::table t;
    t.insert("resolved", impl_->scenarios[c].resolved());
    ss << t << "\n\n";
  }
  return ss.str();
}

}  // namespace imubench::engine
