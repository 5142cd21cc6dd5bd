// The tuner registry: how a parameter set is chosen for a (signal, algorithm) pair.
//   grid          exhaustive over the config's grid (the engine evaluates every cell)
//   nelder_mead   NLopt LN_NELDERMEAD      subplex  NLopt LN_SBPLX      bobyqa  NLopt LN_BOBYQA
//   anms          adaptive Nelder–Mead (Gao & Han 2012 coefficients), box-bounded, first step 0.1 of the range
//   anms_gao_han  Gao & Han's own ANMS as their MATLAB code runs it, unconstrained: INMED 2014's search
//   long_l        the thesis's second, long-filter stage of the adaptive filters' grid (docs/studies/orientation.md)
//   gauss_newton, lm   Ceres on the residual vector (numeric derivatives)
// Continuous tuners minimise within box bounds, starting from the best grid point (coordinates named in
// the row's `start` from an earlier row's tuned optimum instead: runner.cpp). A positive scale (a
// Kalman alpha over nine decades) is searched in log10 of the parameter (docs/studies/orientation.md#search-space):
// run_tuner maps the coordinates flagged in TuneProblem::log10 there and back, so every tuner —
// NLopt, anms, Ceres — sees the same transformed problem; the engine flags them by log10_space().
// An unconstrained tuner (anms_gao_han, long_l) ignores the bounds and searches every coordinate linearly.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace imubench::engine {

struct TuneProblem {
  std::function<double(const std::vector<double>&)> objective;                  ///< minimised
  std::function<std::vector<double>(const std::vector<double>&)> residuals;     ///< optional (gauss_newton, lm)
  /// Optional: `objective` at several points, in order, computed together (the engine runs them in
  /// parameter lanes, docs/architecture.md#parameter-lanes). long_l uses it for each length's points.
  std::function<std::vector<double>(const std::vector<std::vector<double>>&)> objectives;
  std::vector<double> x0, lo, hi;
  /// Per coordinate: searched in u = log10(x) (needs 0 < lo); empty = every coordinate linear.
  std::vector<bool> log10;
  int max_evaluations = 300;  ///< the thesis configs' maxeval (docs/studies/orientation.md#tuners)
  /// Stop when the step in every coordinate is below this relative to x (a log10 coordinate: an
  /// absolute step of xtol_rel / ln 10 in u; see each tuner for its linear-coordinate form).
  double xtol_rel = 1e-6;
  /// The grid stage this tuner continues (long_l): each grid point's tuned coordinates and value.
  std::vector<std::vector<double>> grid_x;
  std::vector<double> grid_f;
  /// long_l: the filter lengths of the second stage (coordinate 0 is the length) and how many grid
  /// steps around the anchor each other coordinate spans.
  std::vector<double> long_l;
  int long_l_steps = 1;
};

/// The rule for a real tuned parameter: searched in log10 when both bounds are positive and span
/// at least two decades (hi >= 100 lo). Integer parameters stay linear (the engine's choice).
bool log10_space(double lo, double hi);
/// True for a tuner that ignores bounds (and so log10 coordinates): anms_gao_han, long_l.
bool tuner_is_unconstrained(const std::string& name);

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
