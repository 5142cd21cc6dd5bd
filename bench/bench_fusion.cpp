// Cost of every registered orientation filter: ns per sample, one thread, double precision
// (targets in docs/performance.md: kf < 10, madgwick MARG < 40, RLS family at L = 1 < 30, vqf <= 362),
// and the forms compared with their peers on BROAD-like input (fusion_broad/*, the descriptors'
// "broad" variants; targets, the peers' times: mahony <= 40, madgwick float32 <= 58,
// fusion_ahrs <= 36, vqf <= 250).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/param_lanes.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/registry.hpp"
#include "tests/support/random_draws.hpp"

namespace {
using namespace imubench;

struct Input {
  std::vector<Vec3> gyr, acc, mag;
};

// A slowly tumbling body with noise (no synthesizer dependency), sampled at fs.
Input tumbling(double fs) {
  Input s;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Earth earth;
  const Vec3 w(0.3, -0.2, 0.25);
  for (int k = 0; k < 4096; ++k) {
    const Quat q = quat_exp(w * (k / fs));
    s.gyr.push_back(w + 0.002 * test::draw_vec3(rng, n));
    s.acc.push_back(q.conjugate() * Vec3(0, 0, earth.gravity_m_s2) + 0.05 * test::draw_vec3(rng, n));
    s.mag.push_back(q.conjugate() * earth.m_e() + 0.3 * test::draw_vec3(rng, n));
  }
  return s;
}

// 100 Hz.
const Input& input() {
  static const Input in = tumbling(100.0);
  return in;
}

void run_filter(benchmark::State& st, const std::string& name, const ParamSet& params) {
  auto f = make_filter(name, params);
  const Input& in = input();
  const bool mag = f->uses_mag();
  // Each filter's own output: the angle for the 1-D filters, q_eb for the 3-D ones (their angle() is
  // a projection of q_eb for the 1-D studies, costing an atan2 that is not part of the filter).
  const bool limb = find_algorithm(name)->descriptor.kind == AlgorithmKind::limb_angle_filter;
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

// The input as a series at fs (with the magnetometer when `mag`).
ImuSeries input_series(bool mag, double fs = 100.0) {
  const Input& in = fs == 100.0 ? input() : tumbling(fs);
  ImuSeries s;
  s.fs_hz = fs;
  s.has_mag = mag;
  for (std::size_t k = 0; k < in.gyr.size(); ++k) {
    s.t_s.push_back(static_cast<double>(k) / fs);
    s.gyr_b.push_back(in.gyr[k]);
    s.acc_b.push_back(in.acc[k]);
    if (mag) s.mag_b.push_back(in.mag[k]);
  }
  return s;
}

// Items and the ns/sample counter for a benchmark whose iteration runs a whole series of n samples.
void per_sample(benchmark::State& st, std::size_t n) {
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
  st.counters["ns/sample"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// A filter's run() on the whole input as the studies run it: its shared inputs (the 1-D filters'
// inputs, a marker, QUEST attitudes) computed once per series and handed over before every run,
// then the batch path; the 1-D filters' angle, the 3-D filters' quaternion (with_angle = false:
// the per-sample 1-D projection is an atan2 outside the filter); time per sample, next to the
// streaming fusion/<name>.
void run_batch(benchmark::State& st, const std::string& name, const ParamSet& params, bool limb, double fs = 100.0) {
  auto f = make_filter(name, params);
  const ImuSeries s = input_series(!limb && f->uses_mag(), fs);
  std::vector<std::pair<SharedInput, std::shared_ptr<const void>>> shared;
  for (SharedInput& in : f->shared_inputs()) shared.emplace_back(in, in.compute(s));
  double sink = 0.0;
  for (auto _ : st) {
    for (auto& [in, value] : shared) in.use(value);
    const FilterOutput out = f->run(s, !limb, limb);
    sink += limb ? out.angle_rad.back() : out.q_eb.back().w();
  }
  benchmark::DoNotOptimize(sink);
  per_sample(st, s.size());
}

// Parameter lanes (docs/architecture.md#parameter-lanes): run_lanes over kParamLanes parameter sets
// that differ in the descriptor's lane parameters (each the default times 1 - 0.001 i), shared inputs
// handed over as the study does, the outputs of run_batch (the 1-D angle, the 3-D quaternion); ns
// per sample per parameter set, next to fusion_batch/<name>, which is one parameter set through run().
void run_lanes(benchmark::State& st, const AlgorithmInfo& a, const ParamSet& params) {
  const bool limb = a.descriptor.kind == AlgorithmKind::limb_angle_filter;
  std::vector<std::unique_ptr<OrientationFilter>> filters;
  std::vector<OrientationFilter*> lanes;
  for (std::size_t i = 0; i < kParamLanes; ++i) {
    ParamSet ps = params;
    for (const std::string& name : a.descriptor.lane_params)
      for (const ParamSpec& spec : a.params)
        if (spec.name == name) ps[name] = std::get<double>(spec.default_value) * (1.0 - 0.001 * static_cast<double>(i));
    lanes.push_back(filters.emplace_back(make_filter(a.name, ps)).get());
  }
  const ImuSeries s = input_series(!limb && lanes.front()->uses_mag());
  std::vector<std::shared_ptr<const void>> shared;  // computed once, handed to every lane (the study's cache)
  for (SharedInput& in : lanes.front()->shared_inputs()) shared.push_back(in.compute(s));
  double sink = 0.0;
  for (auto _ : st) {
    for (OrientationFilter* f : lanes) {
      std::vector<SharedInput> ins = f->shared_inputs();
      for (std::size_t j = 0; j < ins.size(); ++j) ins[j].use(shared[j]);
    }
    const std::vector<FilterOutput> out = lanes.front()->run_lanes(lanes, s, !limb, limb);
    sink += limb ? out.back().angle_rad.back() : out.back().q_eb.back().w();
  }
  benchmark::DoNotOptimize(sink);
  per_sample(st, s.size() * kParamLanes);
}

const bool registered = [] {
  for (const AlgorithmInfo* a : algorithms_of(Family::filter)) {
    const Descriptor& d = a->descriptor;
    const bool limb = d.kind == AlgorithmKind::limb_angle_filter;
    // fusion/<name>: streaming, one update() per iteration (ns per iteration = ns/sample).
    benchmark::RegisterBenchmark(("fusion/" + a->name).c_str(), [n = a->name](benchmark::State& st) { run_filter(st, n, {}); });
    if (d.bench_batch)
      benchmark::RegisterBenchmark(("fusion_batch/" + a->name).c_str(),
                                   [n = a->name, limb](benchmark::State& st) { run_batch(st, n, {}, limb); });
    if (!d.lane_params.empty())
      benchmark::RegisterBenchmark(("fusion_lanes/" + a->name).c_str(), [a](benchmark::State& st) { run_lanes(st, *a, {}); });
    // The descriptor's variants: e.g. the RLS family at the thesis grids' longer L; the forms
    // compared with their peers on BROAD-like input (MARG at 285.714 Hz, run() as the studies do).
    for (const BenchVariant& v : d.bench) {
      const std::string suffix = v.name.empty() ? "" : "/" + v.name;
      if (v.input == "broad") {
        benchmark::RegisterBenchmark(("fusion_broad/" + a->name + suffix).c_str(),
                                     [n = a->name, v, limb](benchmark::State& st) { run_batch(st, n, v.params, limb, 285.714); });
        continue;
      }
      const std::string kind = d.bench_batch && d.bench_batch_variants ? "fusion_batch/" : "fusion/";
      benchmark::RegisterBenchmark((kind + a->name + suffix).c_str(), [n = a->name, v, limb, kind](benchmark::State& st) {
        if (kind == "fusion/")
          run_filter(st, n, v.params);
        else
          run_batch(st, n, v.params, limb);
      });
      if (!d.lane_params.empty())
        benchmark::RegisterBenchmark(("fusion_lanes/" + a->name + suffix).c_str(),
                                     [a, v](benchmark::State& st) { run_lanes(st, *a, v.params); });
    }
  }
  return true;
}();
}  // namespace
