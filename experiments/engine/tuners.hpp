// The tuner registry: how a parameter set is chosen for a (signal, algorithm) pair.
//   grid          exhaustive over the config's grid (the engine evaluates every cell)
//   nelder_mead   NLopt LN_NELDERMEAD      subplex  NLopt LN_SBPLX      bobyqa  NLopt LN_BOBYQA
//   anms          adaptive Nelder–Mead (Gao & Han 2012 coefficients), as INMED 2014 used
//   gauss_newton, lm   Ceres on the residual vector (numeric derivatives)
// Continuous tuners minimise within box bounds, starting from the best grid point (coordinates named in
// the row's `start` from an earlier row's tuned optimum instead: runner.cpp).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace imubench::engine {

struct TuneProblem {
  std::function<double(const std::vector<double>&)> objective;                  ///< minimised
  std::function<std::vector<double>(const std::vector<double>&)> residuals;     ///< optional (gauss_newton, lm)
  std::vector<double> x0, lo, hi;
  int max_evaluations = 300;
  double xtol_rel = 1e-4;
};

struct TuneResult {
  std::vector<double> x;
  double value = 0.0;
  int evaluations = 0;
  bool converged = false;
  std::string message;
};

bool is_tuner(const std::string& name);
std::string tuner_names();
std::vector<std::pair<std::string, std::string>> tuner_list();  ///< name, description
/// Runs a continuous tuner ("grid" is not one: the engine enumerates grids itself).
TuneResult run_tuner(const std::string& name, const TuneProblem& problem);

}  // namespace imubench::engine
