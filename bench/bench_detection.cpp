// Cost of every registered detector: ns per sample (items_per_second) on a 40 Hz, 60 s signal, at
// the defaults (the thesis's real-data optima = the authors' 2015 operating points), for every
// input and form the detector has and the variants its descriptor names (norms, envelope, noise
// update; the magnitude detectors at W = 5 and W = 150, where the O(1) sliding update makes the
// ratio about 1).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/registry.hpp"
#include "tests/support/random_draws.hpp"

namespace {

using imubench::ImuSeries;
using imubench::ParamSet;
using imubench::Vec3;

// 60 s at 40 Hz: 10 s rest / 10 s walking-like motion alternating, gravity along a fixed tilt.
const ImuSeries& bench_signal() {
  static const ImuSeries s = [] {
    ImuSeries x;
    x.fs_hz = 40.0;
    x.source = "bench:rest_motion";
    std::mt19937_64 rng(1);
    std::normal_distribution<double> nd(0.0, 1.0);
    const Vec3 g = imubench::kStandardGravity * Vec3(0.2, -0.3, 0.93).normalized();
    for (std::size_t k = 0; k < 2400; ++k) {
      const double t = static_cast<double>(k) / 40.0;
      const bool moving = static_cast<int>(t / 10.0) % 2 == 1;
      const double ph = 2.0 * imubench::kPi * 1.8 * t;
      Vec3 a = g + 0.01 * imubench::kStandardGravity * imubench::test::draw_vec3(rng, nd);
      Vec3 w = imubench::deg2rad(1.0) * imubench::test::draw_vec3(rng, nd);
      if (moving) {
        a += 0.3 * imubench::kStandardGravity * Vec3(std::sin(ph), 0.5 * std::cos(ph), 0.2 * std::sin(2 * ph));
        w += imubench::deg2rad(100.0) * Vec3(0.3 * std::cos(ph), std::sin(ph), 0.1);
      }
      x.t_s.push_back(t);
      x.acc_b.push_back(a);
      x.gyr_b.push_back(w);
    }
    return x;
  }();
  return s;
}

void run_score(benchmark::State& state, const std::string& name, const ParamSet& params) {
  const auto det = imubench::make_detector(name, params);
  const auto& s = bench_signal();
  // One untimed pass: first-touch allocations and caches are not per-sample cost.
  benchmark::DoNotOptimize(det->score(s).data());
  for (auto _ : state) {
    auto score = det->score(s);
    benchmark::DoNotOptimize(score.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.size()));
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(s.size()),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// fsd/ltsd: spectra once, then the gated recursion for each of the 8 coarse thresholds 0..28 dB.
void run_sweep(benchmark::State& state, const std::string& name, const ParamSet& params) {
  const auto det = imubench::make_detector(name, params);
  const auto& s = bench_signal();
  std::vector<std::uint8_t> ref(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) ref[k] = static_cast<int>(s.t_s[k] / 10.0) % 2;
  const std::vector<double> th{0, 4, 8, 12, 16, 20, 24, 28};
  for (auto _ : state) {
    auto c = det->sweep(s, ref, th);
    benchmark::DoNotOptimize(c.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.size()));
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(s.size()),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

std::string label(const std::string& name, const ParamSet& p) {
  std::string s = "detect/" + name;
  for (const auto& [k, v] : p) s += "/" + k + ":" + imubench::param_value_str(v);
  return s;
}

void add(const std::string& name, const ParamSet& p) {
  benchmark::RegisterBenchmark(label(name, p).c_str(), [name, p](benchmark::State& st) { run_score(st, name, p); });
}

const int registered = [] {
  for (const imubench::AlgorithmInfo* a : imubench::algorithms_of(imubench::Family::detector)) {
    std::vector<std::string> inputs{""}, forms{""};
    for (const auto& p : a->params) {
      if (p.name == "input") inputs = p.choices;
      if (p.name == "form") forms = p.choices;
    }
    for (const auto& in : inputs)
      for (const auto& f : forms) {
        ParamSet p;
        if (!in.empty()) p["input"] = in;
        if (!f.empty()) p["form"] = f;
        add(a->name, p);
      }
    for (const auto& v : a->descriptor.bench) add(a->name, v.params);
    // The threshold-dependent detectors (gated noise spectrum): the sweep of 8 thresholds.
    if (imubench::make_detector(a->name)->threshold_dependent())
      benchmark::RegisterBenchmark(("detect_sweep8/" + a->name).c_str(), [n = a->name](benchmark::State& st) { run_sweep(st, n, {}); });
  }
  return 0;
}();

}  // namespace
