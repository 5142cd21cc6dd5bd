// Synthesizer throughput (docs/synth.md#performance): samples per second on one core, all channels
// and truth, per scenario and preset. Targets: daily_activity + wagyromag >= 2e6 samples/s,
// calib_random_static + mems16 >= 4e6.
#include <benchmark/benchmark.h>

#include <string>

#include <toml++/toml.h>

#include "synth/synth.hpp"

namespace {

using imubench::synth::Scenario;

Scenario make(const std::string& scenario, const std::string& preset, const std::string& extra = "") {
  const std::string text = "[source]\nkind = \"synth\"\nscenario = \"" + scenario + "\"\npreset = \"" + preset +
                           "\"\nduration_s = 600.0\nfs_hz = 100.0\n" + extra;
  const toml::table t = toml::parse(std::string_view(text), std::string_view("bench.toml"));
  return Scenario::from_toml(*t["source"].as_table(), t["synth"].as_table(), "bench.toml");
}

void run(benchmark::State& state, const Scenario& s) {
  std::uint64_t seed = 1;
  std::size_t samples = 0;
  imubench::synth::SynthResult r;  // reused across trials, as the engine does per thread
  for (auto _ : state) {
    s.generate_into(seed++, 0, r);
    if (r.sets.empty()) samples += r.series.size();
    for (const auto& x : r.sets) samples += x.size();
    benchmark::DoNotOptimize(r.series.acc_b.data());
  }
  state.SetItemsProcessed(std::int64_t(samples));
}

void BM_SynthDailyWagyromag(benchmark::State& st) { run(st, make("daily_activity", "wagyromag")); }
void BM_SynthDailyWagyromagCounts(benchmark::State& st) {
  run(st, make("daily_activity", "wagyromag", "output_units = \"counts\"\n"));
}
void BM_SynthDailyIdeal(benchmark::State& st) { run(st, make("daily_activity", "ideal")); }
void BM_SynthDailyThesisWhite(benchmark::State& st) { run(st, make("daily_activity", "thesis_white")); }
// The thesis preset: modulated gait phase and gain, transitions.
void BM_SynthDailyThesis(benchmark::State& st) { run(st, make("daily_activity", "thesis")); }
void BM_SynthLimbPitchMixed(benchmark::State& st) {
  run(st, make("limb_pitch", "thesis_white", "[synth.limb_pitch]\nintensity = \"mixed\"\n"));
}
void BM_SynthRotation3dMems16(benchmark::State& st) {
  run(st, make("random_rotation_3d", "mems16", "[synth.sensor.mag]\nmag_dist_rate_per_min = 2.0\n"));
}
void BM_SynthCalibRandomStaticMems16(benchmark::State& st) {
  run(st, make("calib_random_static", "mems16", "[synth.calib_random_static]\nsets = 1\n"));
}
void BM_SynthCalibSixPositionThesis(benchmark::State& st) {
  run(st, make("calib_six_position", "calib_thesis", "[synth.calib_six_position]\nsets = 1\n"));
}
void BM_SynthCalibSphereThesis(benchmark::State& st) {
  run(st, make("calib_sphere", "calib_thesis", "[synth.calib_sphere]\nsets = 1\nrandom_holes = 2\n"));
}
void BM_SynthCalibGyroAll(benchmark::State& st) {
  run(st, make("calib_gyro_rotations", "calib_thesis", "[synth.calib_gyro_rotations]\nsets = 1\nmode = \"all\"\n"));
}

}  // namespace

BENCHMARK(BM_SynthDailyWagyromag)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthDailyWagyromagCounts)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthDailyIdeal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthDailyThesisWhite)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthDailyThesis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthLimbPitchMixed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthRotation3dMems16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthCalibRandomStaticMems16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthCalibSixPositionThesis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthCalibSphereThesis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthCalibGyroAll)->Unit(benchmark::kMillisecond);
