// Every continuous tuner finds the known minimum of a smooth bounded problem.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/engine/seeds.hpp"
#include "experiments/engine/tuners.hpp"

using namespace imubench::engine;

namespace {

class Tuners : public ::testing::TestWithParam<std::string> {};

TEST_P(Tuners, FindsTheMinimumOfAShiftedQuadraticTo1e3) {
  TuneProblem p;
  // minimum at (1.5, -0.5) inside [-5, 5]^2, with a cross term so the axes are coupled
  p.objective = [](const std::vector<double>& x) {
    const double a = x[0] - 1.5, b = x[1] + 0.5;
    return a * a + 3 * b * b + a * b;
  };
  p.residuals = [](const std::vector<double>& x) {
    const double a = x[0] - 1.5, b = x[1] + 0.5;
    return std::vector<double>{a + 0.5 * b, std::sqrt(2.75) * b};  // r·r = a² + ab + 3b²
  };
  p.x0 = {-3.0, 4.0};
  p.lo = {-5.0, -5.0};
  p.hi = {5.0, 5.0};
  p.max_evaluations = 2000;
  p.xtol_rel = 1e-8;
  const TuneResult r = run_tuner(GetParam(), p);
  EXPECT_NEAR(r.x[0], 1.5, 1e-3) << r.message;
  EXPECT_NEAR(r.x[1], -0.5, 1e-3) << r.message;
  EXPECT_LT(r.value, 1e-5);
}

TEST_P(Tuners, RespectsTheBoundsWhenTheMinimumIsOutside) {
  TuneProblem p;
  p.objective = [](const std::vector<double>& x) { return (x[0] - 10.0) * (x[0] - 10.0) + x[1] * x[1]; };
  p.residuals = [](const std::vector<double>& x) { return std::vector<double>{x[0] - 10.0, x[1]}; };
  p.x0 = {0.0, 1.0};
  p.lo = {-2.0, -2.0};
  p.hi = {2.0, 2.0};
  p.max_evaluations = 2000;
  const TuneResult r = run_tuner(GetParam(), p);
  EXPECT_LE(r.x[0], 2.0 + 1e-12);
  EXPECT_NEAR(r.x[0], 2.0, 1e-3) << r.message;
}

// A scale parameter (a Kalman alpha): minimum at 1e4 inside [0.01, 1e8], started two decades below
// with the configs' defaults (xtol_rel, max_evaluations). r² = x/1e4 + 1e4/x - 2.
TEST_P(Tuners, FindsAScaleMinimumAt1e4From100To1e3Relative) {
  TuneProblem p;
  p.residuals = [](const std::vector<double>& x) { return std::vector<double>{std::sqrt(x[0] / 1e4) - std::sqrt(1e4 / x[0])}; };
  p.objective = [&p](const std::vector<double>& x) { const double r = p.residuals(x)[0]; return 2.0 + r * r; };
  p.x0 = {100.0};
  p.lo = {0.01};
  p.hi = {1e8};
  p.log10 = {log10_space(p.lo[0], p.hi[0])};
  const TuneResult r = run_tuner(GetParam(), p);
  EXPECT_NEAR(r.x[0] / 1e4, 1.0, 1e-3) << r.message << " after " << r.evaluations << " evaluations";
  EXPECT_LE(r.evaluations, 300);
}

// The start is evaluated as given (it is a grid point or another row's optimum), bounds hold exactly.
TEST_P(Tuners, Log10StartIsEvaluatedBitForBitAndBoundsHold) {
  const double x0 = 0.3;
  ASSERT_NE(std::pow(10.0, std::log10(x0)), x0);  // else this test could not fail
  std::vector<double> first;
  TuneProblem p;
  p.objective = [&](const std::vector<double>& x) {
    if (first.empty()) first = x;
    return (x[0] - 1e-3) * (x[0] - 1e-3) + (x[1] - 5.0) * (x[1] - 5.0);
  };
  p.residuals = [&](const std::vector<double>& x) {
    if (first.empty()) first = x;
    return std::vector<double>{x[0] - 1e-3, x[1] - 5.0};
  };
  p.x0 = {x0, 2.0};
  p.lo = {0.01, -10.0};  // the minimum of x[0] lies below its lower bound
  p.hi = {100.0, 10.0};
  p.log10 = {true, false};
  const TuneResult r = run_tuner(GetParam(), p);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0], x0);
  EXPECT_EQ(first[1], 2.0);
  EXPECT_GE(r.x[0], 0.01);
  EXPECT_NEAR(r.x[0], 0.01, 1e-5) << r.message;
  EXPECT_NEAR(r.x[1], 5.0, 1e-3) << r.message;
}

INSTANTIATE_TEST_SUITE_P(All, Tuners, ::testing::Values("nelder_mead", "subplex", "bobyqa", "anms", "gauss_newton", "lm"));

TEST(Tuners, Log10SpaceIsForPositiveBoundsSpanningTwoDecades) {
  EXPECT_TRUE(log10_space(0.01, 1e8));   // Kalman alpha
  EXPECT_TRUE(log10_space(1e-5, 1e3));   // EKF sigma_obs
  EXPECT_TRUE(log10_space(0.01, 10.0));  // Madgwick beta
  EXPECT_TRUE(log10_space(1.0, 100.0));  // exactly two decades
  EXPECT_FALSE(log10_space(1.0, 99.0));
  EXPECT_FALSE(log10_space(0.9, 1.0));   // RLS lambda
  EXPECT_FALSE(log10_space(0.0, 1e8));
  EXPECT_FALSE(log10_space(-5.0, 5.0));
}

TEST(Tuners, Log10NeedsAPositiveLowerBound) {
  TuneProblem p;
  p.objective = [](const std::vector<double>& x) { return x[0] * x[0]; };
  p.x0 = {1.0};
  p.lo = {0.0};
  p.hi = {10.0};
  p.log10 = {true};
  EXPECT_THROW(run_tuner("anms", p), std::invalid_argument);
  p.log10 = {true, false};
  p.lo = {0.1};
  EXPECT_THROW(run_tuner("anms", p), std::invalid_argument);
}

TEST(Tuners, GridIsNotAContinuousTuner) {
  TuneProblem p;
  p.objective = [](const std::vector<double>&) { return 0.0; };
  p.x0 = {0.0};
  p.lo = {-1.0};
  p.hi = {1.0};
  EXPECT_THROW(run_tuner("grid", p), std::invalid_argument);
  EXPECT_TRUE(is_tuner("grid"));
}

TEST(Seeds, DeriveIsSplitmix64OfTheXoredGoldenRatioProduct) {
  // splitmix64 reference value for x = 0: 0xE220A8397B1DCDAF (Vigna's splitmix64.c, first output of seed 0)
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(derive(5, 0), splitmix64(5));
  EXPECT_NE(trial_seed(1, 0, 0), trial_seed(1, 0, 1));
  EXPECT_NE(trial_seed(1, 0, 0), trial_seed(1, 1, 0));
  EXPECT_EQ(trial_seed(42, 3, 9), derive(derive(42, 3), 9));
}

}  // namespace

// anms_gao_han: Gao & Han's ANMS as their MATLAB code runs it (INMED 2014's search), unconstrained.
TEST(AnmsGaoHan, StartsFromTheirLargeSimplexIgnoresBoundsAndStopsOnTheirRule) {
  std::vector<std::vector<double>> seen;
  TuneProblem p;
  p.objective = [&](const std::vector<double>& x) {
    seen.push_back(x);
    const double a = x[0] - 30.0, b = x[1] + 5.0;
    return a * a + 10.0 * b * b;
  };
  p.x0 = {50.0, 0.1};
  p.lo = {40.0, 0.0};  // the minimum (30, -5) lies outside: an unconstrained tuner goes there anyway
  p.hi = {60.0, 1.0};
  p.log10 = {true, false};  // and searches linearly
  p.max_evaluations = 5000;
  p.xtol_rel = 1e-6;
  const TuneResult r = run_tuner("anms_gao_han", p);
  // first simplex: x0 + s e_i and x0 + s (1 - sqrt(3)) / 2 (1, 1), s = min(max(max|x0|, 1), 10) = 10
  ASSERT_GE(seen.size(), 3u);
  const double c = 10.0 * (1.0 - std::sqrt(3.0)) / 2.0;
  EXPECT_EQ(seen[0], (std::vector<double>{60.0, 0.1}));
  EXPECT_EQ(seen[1], (std::vector<double>{50.0, 10.1}));
  EXPECT_EQ(seen[2], (std::vector<double>{50.0 + c, 0.1 + c}));
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.x[0], 30.0, 1e-4);
  EXPECT_NEAR(r.x[1], -5.0, 1e-4);
  EXPECT_EQ(r.evaluations, static_cast<int>(seen.size()));
  // a budget: checked before each step, so a run may overrun it by at most n + 1 = 3
  p.max_evaluations = 20;
  seen.clear();
  const TuneResult b = run_tuner("anms_gao_han", p);
  EXPECT_FALSE(b.converged);
  EXPECT_GT(b.evaluations, 20);
  EXPECT_LE(b.evaluations, 23);
}

// long_l: the thesis's second grid stage (docs/studies/orientation.md): the longest grid filter's best point,
// its neighbours on the other axes, every long length; the per-signal optimum over both stages.
TEST(LongL, EvaluatesTheLongLengthsAroundTheLongestGridFiltersBestPoint) {
  std::vector<std::vector<double>> seen;
  TuneProblem p;
  p.objective = [&](const std::vector<double>& x) {
    seen.push_back(x);
    return std::abs(x[0] - 100.0) + std::abs(x[1] - 0.3);  // best long filter: L = 100, mu = 0.3
  };
  // the grid: L in {1, 10} x mu in {0.1, 0.2, 0.3, 0.4}; at L = 10 the best mu is 0.2
  const std::vector<double> mus{0.1, 0.2, 0.3, 0.4};
  for (double L : {1.0, 10.0})
    for (double mu : mus) {
      p.grid_x.push_back({L, mu});
      p.grid_f.push_back(L == 1.0 ? 50.0 : (mu == 0.2 ? 80.0 : 90.0));
    }
  p.x0 = {1.0, 0.1};
  p.lo = p.hi = {0.0, 0.0};  // ignored
  p.long_l = {20.0, 100.0};
  p.long_l_steps = 1;
  const TuneResult r = run_tuner("long_l", p);
  // (20, 100) x mu in {0.1, 0.2, 0.3}: the anchor's mu and one grid step either side
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(seen.front(), (std::vector<double>{20.0, 0.1}));
  EXPECT_EQ(seen.back(), (std::vector<double>{100.0, 0.3}));
  EXPECT_EQ(r.x, (std::vector<double>{100.0, 0.3}));
  EXPECT_NEAR(r.value, 0.0, 1e-12);
  EXPECT_EQ(r.evaluations, 6);
  // no long filter beats the grid's best: the grid's best stays the optimum
  p.grid_f[0] = -1.0;
  seen.clear();
  const TuneResult g = run_tuner("long_l", p);
  EXPECT_EQ(g.x, (std::vector<double>{1.0, 0.1}));
  EXPECT_EQ(g.value, -1.0);
  // steps = 0: the anchor's other coordinates only
  p.long_l_steps = 0;
  seen.clear();
  (void)run_tuner("long_l", p);
  EXPECT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1], (std::vector<double>{100.0, 0.2}));
}
