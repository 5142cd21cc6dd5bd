// The signal synthesizer's public entry point (docs/synth.md). RECONSTRUCTION: the thesis's
// generator was never published; this is our design, calibrated on real recordings.
//
// A `Scenario` is a validated, resolved source configuration (the `[source]` and `[synth.*]`
// tables of an experiment config); `generate(trial_seed)` is a pure function of it and the seed.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "algorithms/core/types.hpp"

namespace imubench::synth {

/// A configuration error naming the key path (and the file line when known).
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Analytic trajectory in continuous time (tests query any t).
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual Quat q_eb(double t) const = 0;
  virtual Vec3 omega_b(double t) const = 0;
  virtual Vec3 acc_lin_e(double t) const = 0;
};

struct SynthResult {
  ImuSeries series;                          ///< set 0 (the only one outside calibration scenarios)
  std::vector<ImuSeries> sets;               ///< calibration scenarios: every set (sets[0] == series)
  std::shared_ptr<const Trajectory> trajectory;
};

/// Documentation of one config key (for `imubench list synth`).
struct KeyDoc {
  std::string key;      ///< full path, e.g. "synth.sensor.acc.acc_bias0_m_s2"
  std::string default_value;
  std::string doc;
};

class Scenario {
 public:
  /// Validates and resolves `[source]` (kind = "synth") plus the optional `[synth]` table.
  /// `origin` names the file for error messages ("FILE:LINE: key path: message").
  static Scenario from_toml(const toml::table& source, const toml::table* synth, const std::string& origin);

  /// One trial. `trial_seed` = derive(derive(master, cell), trial); `cell_seed` = derive(master, cell)
  /// (used by model_scope = "cell").
  SynthResult generate(std::uint64_t trial_seed, std::uint64_t cell_seed) const;

  /// generate() with an explicit chunk size (samples per chunk; 0 = one shot): the bytes are the
  /// same for every chunk size (the determinism tests check 1, 7 and 65536).
  SynthResult generate_chunked(std::uint64_t trial_seed, std::uint64_t cell_seed, std::size_t chunk) const;

  /// generate() into `out`, reusing its buffers' capacity: keep one SynthResult per thread and a
  /// trial allocates nothing once the buffers have grown (same bytes as generate()).
  void generate_into(std::uint64_t trial_seed, std::uint64_t cell_seed, SynthResult& out, std::size_t chunk = 65536) const;

  const std::string& name() const;  ///< the scenario name after alias resolution
  const std::string& preset() const;  ///< the device preset
  double fs_hz() const;
  /// The resolved configuration, every key with its value (written to config.resolved.toml).
  toml::table resolved() const;

  struct Impl;
  explicit Scenario(std::shared_ptr<const Impl> impl);

 private:
  std::shared_ptr<const Impl> impl_;
};

/// Every key, default and doc string.
std::vector<KeyDoc> list_keys();

}  // namespace imubench::synth
