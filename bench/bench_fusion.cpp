// Cost of every registered orientation filter: ns per sample, one thread, double precision
// (spec-orientation §10; targets kf < 10, madgwick MARG < 40, RLS family at L = 1 < 30, vqf <= 362).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"

namespace {
using namespace imubench;

struct Input {
  std::vector<Vec3> gyr, acc, mag;
};

// A slowly tumbling body with noise (no synthesizer dependency), 100 Hz.
const Input& input() {
  static const Input in = [] {
    Input s;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    const Earth earth;
    const Vec3 w(0.3, -0.2, 0.25);
    for (int k = 0; k < 4096; ++k) {
      const Quat q = quat_exp(w * (k / 100.0));
      s.gyr.push_back(w + 0.002 * Vec3(n(rng), n(rng), n(rng)));
      s.acc.push_back(q.conjugate() * Vec3(0, 0, earth.gravity_m_s2) + 0.05 * Vec3(n(rng), n(rng), n(rng)));
      s.mag.push_back(q.conjugate() * earth.m_e() + 0.3 * Vec3(n(rng), n(rng), n(rng)));
    }
    return s;
  }();
  return in;
}

void run_filter(benchmark::State& st, const std::string& name) {
  auto f = make_filter(name);
  const Input& in = input();
  const bool mag = f->uses_mag();
  // Each filter's own output: the angle for the 1-D filters, q_eb for the 3-D ones (their angle() is
  // a projection of q_eb for the 1-D studies, costing an atan2 that is not part of the filter).
  const bool limb = f->is_limb_angle();
  f->reset(100.0, nullptr);
  std::size_t k = 0;
  double sink = 0.0;
  for (auto _ : st) {
    f->update(in.gyr[k], in.acc[k], mag ? &in.mag[k] : nullptr, 0.01);
    sink += limb ? f->angle() : f->q_eb().w();
    k = (k + 1) & 4095;
  }
  benchmark::DoNotOptimize(sink);
  st.SetLabel("ns/sample");
}

const bool registered = [] {
  for (const auto& a : algorithms())
    if (a.family == Family::filter)
      benchmark::RegisterBenchmark(("fusion/" + a.name).c_str(), [n = a.name](benchmark::State& st) { run_filter(st, n); });
  return true;
}();
}  // namespace
