// Solve time of every registered calibrator on 1,000, 10,000 and 100,000 samples: clean synthetic
// data built from a known SensorModel, so every fit succeeds. Norm methods get raw samples
// (input = samples, coverage check off) on the sphere; a calibrator that needs six labelled poses
// (its descriptor) gets them, N/6 samples each. The gyroscope procedures need rotation sessions
// with aiding triads and are not timed here (docs/performance.md).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <random>
#include <string>

#include "algorithms/registry.hpp"
#include "tests/support/random_draws.hpp"

namespace imubench {
namespace {

SensorModel bench_model() {
  return SensorModel::from_parameters(Vec3(1.02, 0.98, 1.01), 1.565, 1.58, 1.57, 0.01, -0.02, 0.015, Vec3(0.2, -0.3, 0.1));
}

CalibSession sphere_session(std::size_t n) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd(0.0, 1.0);
  const SensorModel m = bench_model();
  CalibSession s;
  s.kind = SensorKind::acc;
  s.ref_norm = 9.80665;
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 d = test::draw_vec3(rng, nd);
    s.y.push_back(m.apply(9.80665 * d.normalized()) + 0.01 * test::draw_vec3(rng, nd));
    s.t_s.push_back(0.01 * static_cast<double>(k));
  }
  return s;
}

CalibSession six_session(std::size_t n) {
  const SensorModel m = bench_model();
  CalibSession s;
  s.ref_norm = 9.80665;
  const char* labels[6] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  for (int k = 0; k < 6; ++k) {
    StaticPose p;
    p.begin = s.y.size();
    for (std::size_t i = 0; i < n / 6; ++i) s.y.push_back(m.apply((k % 2 ? -9.80665 : 9.80665) * Vec3::Unit(k / 2)));
    p.end = s.y.size();
    p.label = labels[k];
    s.poses.push_back(p);
  }
  s.t_s.resize(s.y.size());
  return s;
}

void solve(benchmark::State& st, const std::string& name, std::size_t n) {
  const AlgorithmInfo& info = *find_algorithm(name);
  const bool six = info.descriptor.needs.six_labelled_poses;
  const CalibSession s = six ? six_session(n) : sphere_session(n);
  ParamSet ps;
  for (const auto& p : info.params) {
    if (!six && p.name == "input") ps["input"] = std::string("samples");
    if (!six && p.name == "coverage_policy") ps["coverage_policy"] = std::string("off");
  }
  const auto cal = make_calibrator(name, ps);
  for (auto _ : st) {
    CalibResult r = cal->calibrate(s);
    if (r.status.is_failed()) {
      st.SkipWithError((name + ": " + r.status.code + " " + r.status.message).c_str());
      break;
    }
    benchmark::DoNotOptimize(r.model.A);
  }
  st.counters["samples"] = static_cast<double>(n);
  st.counters["s_per_sample"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                                           benchmark::Counter::kInvert);
}

const int registered = [] {
  // The allocator settings of `imubench` (experiments/cli/main.cpp): without them every 100k-sample
  // solve faults its freshly mmap'd Jacobian in again (perf: ~40 % of the time in page faults and
  // memset), which made 10k -> 100k look 25-40x instead of the ~10x of the arithmetic.
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  for (const AlgorithmInfo* a : algorithms_of(Family::calibrator)) {
    if (make_calibrator(a->name)->sensor() == SensorKind::gyr) continue;
    for (std::size_t n : {std::size_t{1000}, std::size_t{10000}, std::size_t{100000}})
      benchmark::RegisterBenchmark(("calibrate/" + a->name + "/" + std::to_string(n)).c_str(), [name = a->name, n](benchmark::State& st) {
        solve(st, name, n);
      })->Unit(benchmark::kMillisecond);
  }
  return 0;
}();

}  // namespace
}  // namespace imubench
