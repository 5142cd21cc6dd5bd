// The engine side of parameter lanes (docs/architecture.md#parameter-lanes): the grouping of grid
// points into lane batches, the orientation study's batched evaluation against its point-by-point
// one, and the long_l tuner with and without its batched objective.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "algorithms/core/param_lanes.hpp"
#include "algorithms/registry.hpp"
#include "experiments/engine/config.hpp"
#include "experiments/engine/lane_batches.hpp"
#include "experiments/engine/plan.hpp"
#include "experiments/engine/source.hpp"
#include "experiments/engine/study.hpp"
#include "experiments/engine/tuners.hpp"
#include "experiments/workspace/workspace.hpp"

using namespace imubench;
using namespace imubench::engine;

namespace {

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// L x mu x eps, last fastest (as a config's grid), with one point of another L in the middle.
std::vector<ParamSet> grid() {
  std::vector<ParamSet> g;
  for (std::int64_t L : {1, 2})
    for (double mu : {0.1, 0.2, 0.3, 0.4, 0.5})
      for (double eps : {1e-6, 1e-3}) g.push_back({{"L", L}, {"mu", mu}, {"eps", eps}, {"convention", std::string("pitch")}});
  g.insert(g.begin() + 7, ParamSet{{"L", std::int64_t{5}}, {"mu", 0.1}, {"eps", 1e-6}, {"convention", std::string("pitch")}});
  return g;
}

ParamSet without(ParamSet p, const std::vector<std::string>& names) {
  for (const auto& n : names) p.erase(n);
  return p;
}

}  // namespace

TEST(LaneBatches, EveryPointOnceInGridOrderAndEqualOutsideTheLanes) {
  const std::vector<ParamSet> g = grid();
  const std::vector<std::string> lanes{"mu", "eps"};
  const auto batches = lane_batches(g, lanes, 4);
  std::set<std::size_t> seen;
  std::size_t last_first = 0;
  for (std::size_t b = 0; b < batches.size(); ++b) {
    const auto& batch = batches[b];
    ASSERT_FALSE(batch.empty());
    EXPECT_LE(batch.size(), 4u);
    if (b > 0) {
      EXPECT_GT(batch.front(), last_first) << "batches ordered by their first point";
    }
    last_first = batch.front();
    for (std::size_t k = 0; k < batch.size(); ++k) {
      EXPECT_TRUE(seen.insert(batch[k]).second) << "point " << batch[k] << " twice";
      if (k > 0) {
        EXPECT_GT(batch[k], batch[k - 1]);
      }
      EXPECT_EQ(without(g[batch[k]], lanes), without(g[batch.front()], lanes));
    }
  }
  EXPECT_EQ(seen.size(), g.size());
  // 10 points at L = 1 -> 4 + 4 + 2, 1 at L = 5, 10 at L = 2 -> 4 + 4 + 2
  EXPECT_EQ(batches.size(), 7u);
  EXPECT_EQ(batches[0], (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(batches[1], (std::vector<std::size_t>{4, 5, 6, 8}));  // point 7 is the L = 5 one
  EXPECT_EQ(batches[2], (std::vector<std::size_t>{7}));
}

TEST(LaneBatches, NoLaneParametersOrWidthOneGiveOnePointPerBatch) {
  const std::vector<ParamSet> g = grid();
  for (const auto& batches : {lane_batches(g, {}, 8), lane_batches(g, {"mu"}, 1)}) {
    ASSERT_EQ(batches.size(), g.size());
    for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(batches[i], std::vector<std::size_t>{i});
  }
}

// The orientation study's evaluate_lanes gives every point the evaluation evaluate() gives it: the
// metric's bits, the residuals' bits and the status, for each laned filter of a small config.
TEST(ParamLanesEngine, OrientationStudyBatchEqualsPointByPointBitwise) {
  const std::string text = R"(
name = "lanes"
study = "orientation"
trials = 1
master_seed = 3
[source]
kind = "synth"
scenario = "limb_pitch"
fs_hz = 40.0
duration_s = 15.0
preset = "thesis"
[metric]
name = "rmse_deg"
warmup_s = 2.0
[[algorithm]]
name = "nlms_r"
params = { offset_deg = 300.0 }
grid = { L = [1, 3], mu = { logspace = [-3.0, 2.0, 11] } }
[[algorithm]]
name = "qrdrls"
params = { offset_deg = 300.0 }
grid = { L = [1, 4], delta = { logspace = [-3.0, 5.0, 5] }, lambda = [0.9, 0.99, 1.0] }
[[algorithm]]
name = "kf_dynamic"
grid = { alpha1 = { logspace = [-2.0, 8.0, 4] }, alpha2 = { logspace = [-2.0, 8.0, 3] } }
)";
  const auto plan = make_plan(parse_config(text, "lanes.toml"), Workspace::current());
  const SourceItem item = plan->source->load(0);
  for (std::size_t a = 0; a < plan->cfg.algorithms.size(); ++a) {
    const AlgorithmEntry& e = plan->cfg.algorithms[a];
    ASSERT_FALSE(find_algorithm(e.name)->descriptor.lane_params.empty()) << e.name;
    for (const auto& batch : lane_batches(e.points, find_algorithm(e.name)->descriptor.lane_params, kParamLanes)) {
      std::vector<ParamSet> ps;
      for (std::size_t g : batch) ps.push_back(e.grid_point(g));
      const std::vector<Evaluation> got = plan->study->evaluate_lanes(item, a, e, ps);
      ASSERT_EQ(got.size(), ps.size());
      for (std::size_t k = 0; k < ps.size(); ++k) {
        SCOPED_TRACE(e.name + " point " + std::to_string(batch[k]));
        const Evaluation want = plan->study->evaluate(item, a, e, ps[k]);
        EXPECT_EQ(got[k].status.str(), want.status.str());
        ASSERT_EQ(got[k].metrics.size(), want.metrics.size());
        for (std::size_t m = 0; m < want.metrics.size(); ++m) EXPECT_EQ(bits(got[k].metrics[m].value), bits(want.metrics[m].value));
        ASSERT_EQ(got[k].residuals.size(), want.residuals.size());
        for (std::size_t r = 0; r < want.residuals.size(); ++r) ASSERT_EQ(bits(got[k].residuals[r]), bits(want.residuals[r]));
      }
    }
  }
}

// long_l with the batched objective evaluates the same points and finds the same optimum as with
// the point-by-point one.
TEST(ParamLanesEngine, LongLWithBatchedObjectiveEqualsPointByPoint) {
  TuneProblem p;
  std::vector<std::vector<double>> seen_one, seen_many;
  const auto f = [](const std::vector<double>& x) { return std::abs(std::log10(x[0]) - 1.7) + std::abs(x[1] - 0.3); };
  p.objective = [&](const std::vector<double>& x) {
    seen_one.push_back(x);
    return f(x);
  };
  for (double L : {1.0, 10.0})
    for (double mu : {0.1, 0.2, 0.3, 0.4}) {
      p.grid_x.push_back({L, mu});
      p.grid_f.push_back(f({L, mu}));
    }
  p.x0 = {1.0, 0.1};
  p.lo = p.hi = {0.0, 0.0};
  p.long_l = {20.0, 50.0, 100.0};
  const TuneResult one = run_tuner("long_l", p);
  p.objectives = [&](const std::vector<std::vector<double>>& xs) {
    std::vector<double> v;
    for (const auto& x : xs) seen_many.push_back(x), v.push_back(f(x));
    return v;
  };
  const TuneResult many = run_tuner("long_l", p);
  EXPECT_EQ(seen_many, seen_one);
  EXPECT_EQ(many.x, one.x);
  EXPECT_EQ(bits(many.value), bits(one.value));
  EXPECT_EQ(many.evaluations, one.evaluations);
}
