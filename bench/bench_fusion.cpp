// Cost of every registered orientation filter: ns per sample, one thread, double precision
// (targets kf < 10, madgwick MARG < 40, RLS family at L = 1 < 30, vqf <= 362; docs/status.md),
// and the forms compared with their peers on BROAD-like input (fusion_broad/*; targets, the peers' times:
// mahony <= 40, madgwick float32 <= 58, fusion_ahrs <= 36, vqf <= 250).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/core/conventions.hpp"
#include "algorithms/core/quaternion.hpp"
#include "algorithms/fusion/limb_common.hpp"
#include "algorithms/registry.hpp"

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
    s.gyr.push_back(w + 0.002 * Vec3(n(rng), n(rng), n(rng)));
    s.acc.push_back(q.conjugate() * Vec3(0, 0, earth.gravity_m_s2) + 0.05 * Vec3(n(rng), n(rng), n(rng)));
    s.mag.push_back(q.conjugate() * earth.m_e() + 0.3 * Vec3(n(rng), n(rng), n(rng)));
  }
  return s;
}

// 100 Hz.
const Input& input() {
  static const Input in = tumbling(100.0);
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

// The 1-D filters' batch path as the orientation study runs it: inputs precomputed once per series
// (cached across tuner evaluations), one run_limb per series; time per sample.
void run_limb_batch(benchmark::State& st, const std::string& name, const ParamSet& params = {}) {
  auto f = make_filter(name, params);
  auto* lf = dynamic_cast<LimbFilter*>(f.get());
  const ImuSeries s = input_series(false);
  const LimbInputs li = lf->make_inputs(s);
  double sink = 0.0;
  for (auto _ : st) sink += lf->run_limb(s, li, false).angle_rad.back();
  benchmark::DoNotOptimize(sink);
  per_sample(st, s.size());
}

// A 3-D filter's run() on the whole input (its batch path when it has one), quaternion output only
// (with_angle = false: the per-sample 1-D projection is an atan2 outside the filter, and fusion/<name>
// reads q_eb() too); time per sample, next to the streaming fusion/<name>.
void run_3d_batch(benchmark::State& st, const std::string& name, const ParamSet& params = {}, double fs = 100.0) {
  auto f = make_filter(name, params);
  const ImuSeries s = input_series(f->uses_mag(), fs);
  double sink = 0.0;
  for (auto _ : st) sink += f->run(s, true, false).q_eb.back().w();
  benchmark::DoNotOptimize(sink);
  per_sample(st, s.size());
}

const bool registered = [] {
  for (const auto& a : algorithms()) {
    if (a.family != Family::filter) continue;
    // fusion/<name>: streaming, one update() per iteration (ns per iteration = ns/sample).
    benchmark::RegisterBenchmark(("fusion/" + a.name).c_str(), [n = a.name](benchmark::State& st) { run_filter(st, n); });
    const auto f = make_filter(a.name);
    const auto* lf = dynamic_cast<const LimbFilter*>(f.get());
    if (lf != nullptr && lf->takes_limb_inputs())
      benchmark::RegisterBenchmark(("fusion_batch/" + a.name).c_str(), [n = a.name](benchmark::State& st) { run_limb_batch(st, n); });
  }
  // The 3-D filters with a batch path of their own (run() without a virtual call per sample).
  for (const char* name : {"madgwick", "vqf", "fusion_ahrs"})
    benchmark::RegisterBenchmark(("fusion_batch/" + std::string(name)).c_str(),
                                 [n = std::string(name)](benchmark::State& st) { run_3d_batch(st, n); });
  // BROAD-like input (MARG at 285.714 Hz) in the forms compared with their peers: the
  // authors' VQF and Fusion AHRS at their defaults, the C code's float32 Madgwick and Mahony at
  // BROAD's TAGP from the example code's start.
  const std::vector<std::pair<std::string, ParamSet>> broad_forms = {
      {"vqf", {}},
      {"fusion_ahrs", {}},
      {"madgwick", {{"beta", 0.12}, {"mag_ref", std::string("xio2011")}, {"precision", std::string("float32")},
                    {"init", std::string("broad_example")}}},
      {"mahony", {{"kp", 0.74}, {"ki", 0.0012}, {"precision", std::string("float32")}, {"init", std::string("broad_example")}}}};
  for (const auto& [name, params] : broad_forms)
    benchmark::RegisterBenchmark(("fusion_broad/" + name).c_str(),
                                 [n = name, p = params](benchmark::State& st) { run_3d_batch(st, n, p, 285.714); });
  // The RLS family at the longer filters of the thesis grids (orient_synthetic's L axis), where
  // the study spends most of its time; the authors' 300 deg offset as the configs use it.
  for (const char* name : {"rls", "hrls", "qrdrls"})
    for (std::int64_t L : {5, 10})
      benchmark::RegisterBenchmark(("fusion_batch/" + std::string(name) + "/L=" + std::to_string(L)).c_str(),
                                   [n = std::string(name), L](benchmark::State& st) {
                                     run_limb_batch(st, n, {{"L", L}, {"offset_deg", 300.0}});
                                   });
  return true;
}();
}  // namespace
