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

INSTANTIATE_TEST_SUITE_P(All, Tuners, ::testing::Values("nelder_mead", "subplex", "bobyqa", "anms", "gauss_newton", "lm"));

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
