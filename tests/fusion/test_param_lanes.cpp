// Parameter lanes (docs/architecture.md#parameter-lanes): every filter whose descriptor lists lane
// parameters gives each lane of OrientationFilter::run_lanes the bits of that lane's own run(), at
// every ISA level this CPU runs, for a full batch of kParamLanes and the remainder lanes of a second
// (11 parameter sets), with every lane parameter varied across the lanes.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/core/param_lanes.hpp"
#include "algorithms/fusion/adaptive_lanes.hpp"
#include "algorithms/registry.hpp"
#include "fusion/fusion_test_signals.hpp"

using namespace imubench;
using namespace imubench::test;

namespace {

constexpr std::size_t kSets = kParamLanes + 3;

ImuSeries test_signal() {
  SignalOptions o;
  o.duration_s = 12.0;
  o.gyr_noise_rad_s = 0.01;
  o.acc_noise_m_s2 = 0.2;
  o.gyr_bias_rad_s = Vec3(0.0, 0.01, 0.0);
  o.seed = 11;
  return make_pitch_series(0.7, 0.4, 0.2, o);
}

const ParamSpec* spec_of(const AlgorithmInfo& a, const std::string& name) {
  for (const ParamSpec& p : a.params)
    if (p.name == name) return &p;
  return nullptr;
}

// Lane i's value of a lane parameter: the forgetting factors over the thesis grid's range, the
// others the default times a factor from 10^-2 to 10^0.5 (stable for the lms family at L <= 4 on the
// 300 deg offset), in a different order per parameter so that no two lanes share a parameter set;
// a parameter that may be 0 (mahony's ki: the integral term off) is 0 in one lane.
double lane_value(const ParamSpec& spec, double def, std::size_t i, std::size_t salt) {
  const std::string& name = spec.name;
  const std::size_t j = (i * (2 * salt + 3)) % kSets;
  if (spec.min == 0.0 && j == 1) return 0.0;
  if (name == "lambda" || name == "rho") {
    static const double lam[kSets] = {0.9, 0.95, 0.98, 0.99, 0.995, 1.0, 0.97, 0.999, 0.93, 0.985, 0.96};
    return lam[j];
  }
  if (name == "delta") return def * std::pow(10.0, static_cast<double>(j) - 5.0);
  return def * std::pow(10.0, -2.0 + 2.5 * static_cast<double>(j) / static_cast<double>(kSets - 1));
}

std::vector<ParamSet> lane_sets(const AlgorithmInfo& a, const ParamSet& base) {
  std::vector<ParamSet> sets(kSets, base);
  const std::vector<std::string>& lanes = a.descriptor.lane_params;
  for (std::size_t n = 0; n < lanes.size(); ++n) {
    const ParamSpec* spec = spec_of(a, lanes[n]);
    if (spec == nullptr || spec->type != ParamType::real) {
      ADD_FAILURE() << a.name << ": lane parameter '" << lanes[n] << "' is not a real parameter of it";
      continue;
    }
    for (std::size_t i = 0; i < kSets; ++i) sets[i][lanes[n]] = lane_value(*spec, std::get<double>(spec->default_value), i, n);
  }
  return sets;
}

bool has_choice(const AlgorithmInfo& a, const char* name, const char* value) {
  const ParamSpec* p = spec_of(a, name);
  return p != nullptr && std::find(p->choices.begin(), p->choices.end(), value) != p->choices.end();
}

// Fixed parameters that reach the kernels' different paths. Adaptive filters: L = 1 (the closed
// forms), L > 1 (the DCT and the loops), the (R) variants' detrended line, the record_min offset,
// the rig convention. Kalman filters: the defaults, Joseph form from x0 = 0, the author's inmed2014
// form, the RQ switch, the causal variances (which run each lane alone). Attitude filters: MARG,
// IMU from the identity, float32 (which runs each lane alone).
std::vector<ParamSet> bases(const AlgorithmInfo& a) {
  std::vector<ParamSet> b;
  if (spec_of(a, "offset_deg") != nullptr) {
    b = {{{"offset_deg", 300.0}},
         {{"offset_deg", 300.0}, {"L", std::int64_t{4}}},
         {{"offset_rule", std::string("record_min")}, {"L", std::int64_t{3}}, {"convention", std::string("rig")}}};
    if (spec_of(a, "detrend") != nullptr) b.push_back({{"offset_deg", 300.0}, {"detrend", std::string("line")}, {"L", std::int64_t{2}}});
    return b;
  }
  b = {{}, {{"convention", std::string("rig")}}};
  if (has_choice(a, "mode", "6d")) b.push_back({{"mode", std::string("6d")}});
  if (has_choice(a, "init", "identity")) b.push_back({{"mode", std::string("6d")}, {"init", std::string("identity")}});
  if (has_choice(a, "precision", "float32")) b.push_back({{"precision", std::string("float32")}});  // run alone
  if (spec_of(a, "joseph") != nullptr) b.push_back({{"joseph", true}, {"init", std::string("zero")}});
  if (has_choice(a, "form", "inmed2014")) b.push_back({{"form", std::string("inmed2014")}});
  if (has_choice(a, "switch", "RQ")) b.push_back({{"switch", std::string("RQ")}});
  if (has_choice(a, "variance", "causal")) b.push_back({{"variance", std::string("causal")}});
  return b;
}

std::string text(const ParamSet& ps) {
  std::string t;
  for (const auto& [k, v] : ps) t += k + "=" + param_value_str(v) + " ";
  return t;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_bits(const FilterOutput& got, const FilterOutput& want) {
  ASSERT_EQ(got.angle_rad.size(), want.angle_rad.size());
  ASSERT_EQ(got.q_eb.size(), want.q_eb.size());
  for (std::size_t k = 0; k < want.angle_rad.size(); ++k) ASSERT_EQ(bits(got.angle_rad[k]), bits(want.angle_rad[k])) << "sample " << k;
  for (std::size_t k = 0; k < want.q_eb.size(); ++k)
    for (int c = 0; c < 4; ++c) ASSERT_EQ(bits(got.q_eb[k].coeffs()[c]), bits(want.q_eb[k].coeffs()[c])) << "sample " << k;
}

std::vector<IsaLevel> levels_this_cpu_runs() {
  std::vector<IsaLevel> v;
  for (IsaLevel l : {IsaLevel::baseline, IsaLevel::x86_64_v3, IsaLevel::x86_64_v4})
    if (cpu_runs(l)) v.push_back(l);
  return v;
}

}  // namespace

TEST(ParamLanes, EveryLaneHasTheBitsOfItsOwnRunAtEveryIsaLevel) {
  const ImuSeries s = test_signal();
  std::size_t laned = 0;
  for (const AlgorithmInfo* info : algorithms_of(Family::filter)) {
    if (info->descriptor.lane_params.empty()) continue;
    ++laned;
    for (const ParamSet& base : bases(*info)) {
      const std::vector<ParamSet> sets = lane_sets(*info, base);
      std::vector<FilterOutput> want;
      for (const ParamSet& ps : sets) want.push_back(make_filter(info->name, ps)->run(s, true, true));
      for (IsaLevel level : levels_this_cpu_runs()) {
        SCOPED_TRACE(info->name + " " + text(base) + " level " + std::to_string(static_cast<int>(level)));
        set_param_lane_level(level);
        ASSERT_EQ(param_lane_level(), level);
        std::vector<std::unique_ptr<OrientationFilter>> filters;
        std::vector<OrientationFilter*> lanes;
        for (const ParamSet& ps : sets) lanes.push_back(filters.emplace_back(make_filter(info->name, ps)).get());
        const std::vector<FilterOutput> got = lanes.front()->run_lanes(lanes, s, true, true);
        ASSERT_EQ(got.size(), sets.size());
        for (std::size_t i = 0; i < sets.size(); ++i) {
          SCOPED_TRACE("lane " + std::to_string(i));
          expect_same_bits(got[i], want[i]);
        }
      }
    }
  }
  set_param_lane_level(IsaLevel::x86_64_v4);  // back to the highest this CPU runs
  EXPECT_GE(laned, 15u);                      // lms, nlms, mnlms, hrls, qrdrls and their (R) forms; kf, kf_dynamic, kf_quest*; mahony
}

// The kernels themselves (no filter around them, so no fallback can hide a lane): each lane's
// outputs are those of its own AdaptiveKernel::step, for every laned kind at L = 1 (closed forms)
// and L > 1, on a regressor with exact zeros (the rotations and reflections that are skipped).
TEST(ParamLanes, KernelLanesEqualEachKernelsSteps) {
  const std::size_t n = 400;
  std::vector<double> x(n), d(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 0.025;
    x[k] = k % 97 < 5 ? 0.0 : 300.0 + 20.0 * std::sin(1.3 * t) + 0.5 * std::sin(17.0 * t);
    d[k] = 300.0 + 20.0 * std::sin(1.3 * t + 0.05);
  }
  for (AdaptiveKind kind : {AdaptiveKind::lms, AdaptiveKind::nlms, AdaptiveKind::mnlms, AdaptiveKind::hrls, AdaptiveKind::qrdrls}) {
    ASSERT_TRUE(adaptive_kind_has_lanes(kind));
    for (std::size_t L : {1u, 2u, 5u}) {
      std::vector<AdaptiveKernelParams> ps(5);
      for (std::size_t i = 0; i < ps.size(); ++i) {
        ps[i].kind = kind, ps[i].L = L;
        ps[i].mu = (kind == AdaptiveKind::lms ? 1e-7 : 0.05) * static_cast<double>(i + 1);
        ps[i].eps = 1e-6 * static_cast<double>(i + 1), ps[i].rho = 0.9 + 0.02 * static_cast<double>(i);
        ps[i].lambda = 0.95 + 0.01 * static_cast<double>(i), ps[i].p0 = std::pow(10.0, static_cast<double>(i) - 2.0);
      }
      for (IsaLevel level : levels_this_cpu_runs()) {
        SCOPED_TRACE("kind " + std::to_string(static_cast<int>(kind)) + " L " + std::to_string(L) + " level " +
                     std::to_string(static_cast<int>(level)));
        std::vector<AdaptiveKernel> lanes;
        for (const auto& p : ps) lanes.emplace_back(p).reset();
        std::vector<const AdaptiveKernel*> ptrs;
        for (const auto& k : lanes) ptrs.push_back(&k);
        std::vector<double> y(n * kParamLanes);
        run_adaptive_lanes(ptrs, x.data(), d.data(), n, y.data(), level);
        for (std::size_t i = 0; i < ps.size(); ++i) {
          AdaptiveKernel ref(ps[i]);
          ref.reset();
          std::vector<double> u(L, 0.0);
          for (std::size_t k = 0; k < n; ++k) {
            for (std::size_t j = L - 1; j > 0; --j) u[j] = u[j - 1];
            u[0] = x[k];
            ASSERT_EQ(bits(y[k * kParamLanes + i]), bits(ref.step(u.data(), d[k]))) << "lane " << i << " sample " << k;
          }
        }
      }
    }
  }
}

TEST(ParamLanes, MixedClassesFallBackToEachFiltersOwnRun) {
  const ImuSeries s = test_signal();
  auto a = make_filter("nlms", {{"offset_deg", 300.0}});
  auto b = make_filter("kf");
  const FilterOutput wa = make_filter("nlms", {{"offset_deg", 300.0}})->run(s, false, true);
  const FilterOutput wb = make_filter("kf")->run(s, false, true);
  const std::vector<FilterOutput> got = a->run_lanes({a.get(), b.get()}, s, false, true);
  ASSERT_EQ(got.size(), 2u);
  expect_same_bits(got[0], wa);
  expect_same_bits(got[1], wb);
}

TEST(ParamLanes, RlsIsNotLaned) {
  // Its extended-precision covariance recursion has no SIMD form (adaptive_lanes.hpp).
  for (const char* name : {"rls", "rls_r"}) EXPECT_TRUE(find_algorithm(name)->descriptor.lane_params.empty()) << name;
}
