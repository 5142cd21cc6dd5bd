// `imubench synth` output (docs/synth.md#output-series-and-truth): one CSV with one header line
// (the columns `imubench apply` reads, then temp_c, label, set for calibration sessions, and true_*
// truth columns) plus a sidecar JSON (scenario, preset, units, fs, seeds, config hash, and the
// non-per-sample truth), and the reader that turns both back into equal ImuSeries (the round-trip
// test, property test 6 of docs/synth.md#property-tests).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "synth/synth.hpp"

namespace imubench::synth {

/// Writes every set (calibration) or the single series; numbers in shortest round-trip form.
void write_synth_csv(std::ostream& out, const SynthResult& r);
/// The sidecar FILE.json. `config_hash` is hash_resolved(scenario.resolved()).
void write_synth_sidecar(std::ostream& out, const SynthResult& r, const Scenario& scenario, std::uint64_t trial_seed,
                         std::uint64_t cell_seed);
/// FNV-1a 64 of the resolved table's TOML text, as 16 hex digits.
std::string hash_resolved(const toml::table& resolved);
/// Reads CSV_PATH and the sidecar beside it (same stem, .json): one ImuSeries per set.
std::vector<ImuSeries> read_synth_csv_sets(const std::string& csv_path);
/// Set 0 (the only set outside calibration scenarios). Throws std::runtime_error on bad input.
ImuSeries read_synth_csv(const std::string& csv_path);

}  // namespace imubench::synth
