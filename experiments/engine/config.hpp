// Experiment configs (TOML): parsed and validated before any trial. Every error names the file,
// the line (where toml++ knows it) and the key path: "FILE:LINE: algorithm[2].grid.window: ...".
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "algorithms/core/params.hpp"

namespace imubench::engine {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What a config may ask for, checked before anything is allocated (docs/results-format.md):
/// points of one grid axis, grid points of one [[algorithm]] (every axis and sub-grid together),
/// source cells, and work items (cells x trials).
inline constexpr std::size_t kMaxAxisPoints = 100000;
inline constexpr std::size_t kMaxGridPoints = 2000000;
inline constexpr std::size_t kMaxCells = 10000;
inline constexpr std::size_t kMaxWorkItems = 1000000;

/// One parameter axis of a grid: values, linspace = [a, b, n] or logspace = [a, b, n] (decades).
struct GridAxis {
  std::string param;
  std::vector<ParamValue> values;
};

/// A parameter whose start comes from an earlier row's tuned optimum on the same work item
/// (`start = { alpha1 = "KF.alpha" }`: our G-KF starts from (α_KF, α_KF)). A
/// parameter the row does not tune stays at that value throughout its tuning (the INMED 2014
/// KF (QUEST) runs at the QUEST weights the QUEST row found).
struct TunedStart {
  std::string name;           ///< the parameter of this entry
  bool tuned = true;          ///< name is in this entry's `tune` (else: held fixed during the tuning)
  std::size_t param = 0;      ///< tuned: index into this entry's `tune`
  std::size_t row = 0;        ///< index of the earlier entry in ExperimentConfig::algorithms
  std::size_t row_param = 0;  ///< index into that entry's `tune`
};

struct AlgorithmEntry {
  std::string name;                        ///< registry name
  std::string label;                       ///< row name in tables (e.g. "NLMS", "FSD")
  std::vector<std::string> key;            ///< values of the reference table's key columns (default [label])
  std::vector<std::string> reference_key;  ///< key to look up in the reference table (default key)
  ParamSet fixed;                          ///< fixed parameters
  std::vector<GridAxis> grid;              ///< swept parameters (cartesian product)
  std::vector<ParamSet> points;            ///< the valid grid points, last axis fastest (skip_invalid drops the others)
  std::string tuner = "grid";              ///< a tuner registry name
  std::vector<std::string> tune;           ///< parameters the continuous tuner moves
  std::vector<std::pair<double, double>> bounds;  ///< per tuned parameter
  int max_evaluations = 300;                      ///< continuous tuner's evaluation budget (300 in the thesis configs)
  double xtol = 1e-6;                             ///< its step tolerance (TuneProblem::xtol_rel)
  std::vector<double> long_l;                     ///< tuner long_l: the second stage's filter lengths
  int long_l_steps = 1;                           ///< tuner long_l: grid steps either side of the anchor
  std::vector<TunedStart> start;           ///< starts from earlier rows' optima (the rest: the best grid point)
  std::vector<std::size_t> cells;          ///< source cells it runs on (empty: all)
  /// Shown in every [[table]], after a table's `rows` (the row `imubench run CONFIG --with` adds).
  bool in_every_table = false;
  std::string where;                       ///< "FILE:LINE" of the entry, for messages

  /// Number of grid cells (1 without a grid).
  std::size_t grid_size() const { return points.size(); }
  /// Fixed parameters plus grid point i.
  const ParamSet& grid_point(std::size_t i) const { return points[i]; }
};

struct SourceCell {
  std::string label;    ///< "intensity=low", or "" for a single cell
  toml::table source;   ///< the [source] table with this cell's swept values
  toml::table synth;    ///< the [synth] table with this cell's swept values
};

struct TableSpec {
  std::string stem;
  std::string publish = "beyond";  ///< thesis | real | beyond
  std::string reference;           ///< stem in the workspace's reference/thesis (empty: none)
  std::string reference_where;     ///< "FILE:LINE: table[i].reference" for errors found at plan time
  std::optional<std::size_t> cell; ///< source cell shown (default: all cells, one block each)
  std::string title, footnote;
  std::vector<std::string> rows;   ///< labels shown, in this order (empty: every algorithm, config order)
  /// One row per proposal (first key column, e.g. the detector): the variant with the best
  /// per-trial optimum mean (ties: the first in config order), docs/studies/detection.md#per-signal-optimum-tagp-and-held-out.
  bool best_variant = false;
  /// (row, baseline row) label pairs: the row's per-trial improvement over the baseline,
  /// 100 (m_base - m_row) / m_base at each one's per-trial optimum (INMED 2014's gating gain).
  std::vector<std::pair<std::string, std::string>> improvement;
  /// The quantity shown as "ours" (empty: the config's metric): another metric of the same per-trial
  /// optimum (e.g. detection's `agreement`); the TAGP, held-out and transfer columns stay empty then.
  std::string metric;
  /// Dataset recordings the table summarises (empty: every trial of the run), e.g. a subset of a run.
  std::vector<std::string> recordings;

  /// The table a config without [[table]] gets: every row, titled by the config's name.
  static TableSpec named(const std::string& name, const std::string& publish) {
    TableSpec t;
    t.stem = t.title = name;
    t.publish = publish;
    return t;
  }
};

struct ExperimentConfig {
  std::string path;       ///< the file it came from
  std::string name;
  std::string study;      ///< orientation | detection | calibration
  std::string description;
  std::vector<std::string> needs;  ///< configs whose finished runs this one reads (by name, in the same workspace)
  std::size_t trials = 1;
  std::uint64_t master_seed = 0;
  std::string metric;     ///< the headline metric (study default when empty)
  std::string split = "none";  ///< held-out protocol: none | half | loo
  std::string source_kind;     ///< synth | dataset
  std::string dataset;         ///< dataset name (kind = dataset)
  std::vector<std::string> recordings;  ///< subset of a dataset (empty: all)
  std::vector<SourceCell> cells;
  toml::table metric_options;  ///< [metric] table, validated by the study
  std::vector<AlgorithmEntry> algorithms;
  std::vector<TableSpec> tables;
  bool quick = false;
  std::string text;  ///< the file's text (hashed into the manifest)
  /// "FILE:LINE: " of the metric's name, the [source] table and `needs`, for errors found after parsing.
  std::string metric_where, source_where, needs_where;
};

struct LoadOptions {
  bool quick = false;                    ///< apply the [quick] overrides
  std::optional<std::size_t> trials;     ///< --trials
};

/// Parses and validates a config file; throws ConfigError.
ExperimentConfig load_config(const std::string& path, const LoadOptions& options = {});
/// Same, from text (tests).
ExperimentConfig parse_config(const std::string& text, const std::string& origin, const LoadOptions& options = {});

/// Orders config files so that each comes after the configs it needs that are among them (input
/// order otherwise); a cycle is a ConfigError naming it. Reads only each file's name and needs.
std::vector<std::string> dependency_order(const std::vector<std::string>& config_paths);

/// "FILE:LINE: " for a node (or "FILE: " without a line).
std::string where(const std::string& origin, const toml::node* node);

}  // namespace imubench::engine
