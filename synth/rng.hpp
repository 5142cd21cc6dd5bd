// Counter-based random streams of the synthesizer (docs/synth.md#determinism-and-seeds).
// RECONSTRUCTION (own design).
//
// Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC'11)
// is stateless: output = f(key, counter), so any sample's draw can be computed in any order, by any
// thread, in any chunking, and the bytes never change. Normals use Wichura's AS241 (PPND16) inverse
// CDF, one uniform -> one normal (no pairing state, unlike Box-Muller).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace imubench::synth {

/// The engine's seed derivation (experiments/engine/seeds.hpp), repeated here so synth/ does not
/// depend on the engine library; tests check both agree.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
constexpr std::uint64_t derive(std::uint64_t s, std::uint64_t t) { return splitmix64(s ^ (t * 0x9E3779B97F4A7C15ull)); }

/// Frozen stream ids: a new random quantity gets a new id so existing streams never shift.
enum StreamId : std::uint64_t {
  kScript = 1,
  kShape = 2,
  kPlacement = 3,
  kVariation = 4,
  kModelAcc = 10,
  kModelGyr = 11,
  kModelMag = 12,
  kNoiseAcc = 20,
  kNoiseGyr = 23,
  kNoiseMag = 26,  // + axis
  kBiasAcc = 30,
  kBiasGyr = 31,
  kBiasMag = 32,
  kTemp = 40,
  kDisturb = 50,
  kJitter = 60,
  kDrop = 61,
  kHoles = 70,
  kTurnErr = 71,
  kSetBase = 100,  // calibration set k: derive(trial_seed, 100 + k)
};

using PhiloxCounter = std::array<std::uint32_t, 4>;
using PhiloxKey = std::array<std::uint32_t, 2>;

constexpr PhiloxCounter philox4x32_10(PhiloxCounter c, PhiloxKey k) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u, kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = std::uint64_t(kM0) * c[0];
    const std::uint64_t p1 = std::uint64_t(kM1) * c[2];
    c = {std::uint32_t(p1 >> 32) ^ c[1] ^ k[0], std::uint32_t(p1), std::uint32_t(p0 >> 32) ^ c[3] ^ k[1],
         std::uint32_t(p0)};
    k[0] += kW0;
    k[1] += kW1;
  }
  return c;
}

/// u = ((x64 >> 11) + 0.5) 2^-53, strictly inside (0, 1). The top value (x >> 11 = 2^53 - 1) rounds
/// to 1.0 in double, which would give an infinite normal: it maps to 1 - 2^-53 instead.
constexpr double uniform_from_bits(std::uint64_t x) {
  const double u = (double(x >> 11) + 0.5) * 0x1p-53;
  return u < 1.0 ? u : 1.0 - 0x1p-53;
}

/// Wichura AS241 PPND16: the standard normal quantile of p in (0, 1), ~1e-16 relative.
double normal_quantile(double p);
/// z[i] = normal_quantile(p[i]) bit for bit, n <= any; the central branch runs as a plain loop.
void normal_quantile_n(const double* p, double* z, int n);

/// One stream: a key and the counter layout (index low 32, component, index high 32, 0).
class CounterRng {
 public:
  constexpr CounterRng() = default;
  constexpr explicit CounterRng(std::uint64_t key) : key_{std::uint32_t(key), std::uint32_t(key >> 32)} {}
  constexpr PhiloxCounter block(std::uint64_t index, std::uint32_t component) const {
    return philox4x32_10({std::uint32_t(index), component, std::uint32_t(index >> 32), 0u}, key_);
  }
  constexpr double uniform(std::uint64_t index, std::uint32_t component) const {
    const auto b = block(index, component);
    return uniform_from_bits(std::uint64_t(b[0]) | (std::uint64_t(b[1]) << 32));
  }
  double normal(std::uint64_t index, std::uint32_t component) const { return normal_quantile(uniform(index, component)); }

 private:
  PhiloxKey key_{0u, 0u};
};

/// Sequential draws (script, shape, device): counter (draw_index, component 0).
class SeqRng {
 public:
  SeqRng() = default;
  explicit SeqRng(std::uint64_t key) : rng_(key) {}
  double uniform() { return rng_.uniform(n_++, 0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() { return normal_quantile(uniform()); }
  /// Integer uniform in [lo, hi] (inclusive).
  long integer(long lo, long hi) {
    const double u = uniform();
    long v = lo + long(std::floor(u * double(hi - lo + 1)));
    return v > hi ? hi : v;
  }
  std::uint64_t draws() const { return n_; }

 private:
  CounterRng rng_;
  std::uint64_t n_ = 0;
};

}  // namespace imubench::synth
