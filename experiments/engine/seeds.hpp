// Seed derivation (docs/synth.md#determinism-and-seeds): derive(s, t) = splitmix64(s ^ (t * 0x9E3779B97F4A7C15)).
// trial_seed = derive(derive(master_seed, source_cell), trial_index).
#pragma once

#include <cstdint>

namespace imubench::engine {

constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
constexpr std::uint64_t derive(std::uint64_t s, std::uint64_t t) { return splitmix64(s ^ (t * 0x9E3779B97F4A7C15ull)); }
constexpr std::uint64_t trial_seed(std::uint64_t master, std::uint64_t source_cell, std::uint64_t trial_index) {
  return derive(derive(master, source_cell), trial_index);
}

}  // namespace imubench::engine
