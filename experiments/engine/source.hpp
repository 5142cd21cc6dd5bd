// Sources: what a work item reads — one synthesized trial (per source cell and trial index) or one
// recording of a dataset. Everything downstream sees an ImuSeries with truth.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/types.hpp"
#include "experiments/engine/config.hpp"

namespace imubench::engine {

struct SourceItem {
  std::size_t item = 0, cell = 0, trial = 0;
  std::string id;               ///< recording id, or "trial_NNNN"
  std::uint64_t data_seed = 0;  ///< synth trials (0 for recordings)
  std::vector<ImuSeries> sets;  ///< sets[0] is the signal; calibration sessions carry every set
  /// A dataset recording's extra per-sample channels (e.g. pyshoe_vicon's stored zv_vicon_opt labels).
  std::map<std::string, std::vector<double>> channels;
  /// The filters' shared inputs of sets[0] (OrientationFilter::shared_inputs: gating markers, QUEST
  /// attitudes, 1-D inputs) by key, filled on first use and reused by every evaluation of this item;
  /// each key's owner knows its type. No lock: one thread owns a work item.
  mutable std::map<std::string, std::shared_ptr<const void>> cached;
};

/// Plans the source of a run: validates every cell's synth config (or the dataset and its
/// recordings) before any trial; then `load(item)` is thread-safe and deterministic.
class Source {
 public:
  explicit Source(const ExperimentConfig& cfg);
  ~Source();
  std::size_t cells() const;
  std::size_t trials() const;  ///< per cell (the dataset's recordings for kind = dataset)
  std::size_t items() const { return cells() * trials(); }
  SourceItem load(std::size_t item) const;
  std::string trial_id(std::size_t trial) const;
  /// The resolved source (every key with its value), per cell, for config.resolved.toml.
  std::string resolved_toml() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace imubench::engine
