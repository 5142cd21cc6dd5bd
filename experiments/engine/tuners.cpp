#include "experiments/engine/tuners.hpp"

#include <algorithm>
#include <ceres/ceres.h>
#include <cmath>
#include <limits>
#include <nlopt.h>
#include <numeric>
#include <stdexcept>

namespace imubench::engine {

namespace {

const std::vector<std::pair<std::string, std::string>>& list() {
  static const std::vector<std::pair<std::string, std::string>> l{
      {"grid", "exhaustive search over the config grid"},
      {"nelder_mead", "Nelder-Mead simplex (NLopt LN_NELDERMEAD), box-bounded"},
      {"subplex", "Subplex (Rowan 1990; NLopt LN_SBPLX), box-bounded"},
      {"bobyqa", "BOBYQA quadratic model (Powell 2009; NLopt LN_BOBYQA), box-bounded"},
      {"anms", "adaptive Nelder-Mead (Gao & Han 2012 coefficients); bounds by projection, first step 0.1 of the range"},
      {"anms_gao_han", "Gao & Han's ANMS as their MATLAB code runs it (INMED 2014's search): unconstrained, linear"},
      {"long_l",
       "the thesis's long-filter second stage: long_l lengths at the best point of the grid's longest, +- long_l_steps grid steps"},
      {"gauss_newton", "Gauss-Newton on the residual vector (Ceres, numeric derivatives)"},
      {"lm", "Levenberg-Marquardt on the residual vector (Ceres, numeric derivatives)"},
  };
  return l;
}

struct Counted {
  const TuneProblem* p;
  int evals = 0;
  double operator()(const std::vector<double>& x) {
    ++evals;
    const double v = p->objective(x);
    return std::isfinite(v) ? v : std::numeric_limits<double>::max();
  }
  /// The values at xs, through p->objectives when the problem has it.
  std::vector<double> many(const std::vector<std::vector<double>>& xs) {
    if (!p->objectives) {
      std::vector<double> v;
      for (const auto& x : xs) v.push_back((*this)(x));
      return v;
    }
    evals += static_cast<int>(xs.size());
    std::vector<double> v = p->objectives(xs);
    for (double& f : v) f = std::isfinite(f) ? f : std::numeric_limits<double>::max();
    return v;
  }
};

double nlopt_trampoline(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  auto* c = static_cast<Counted*>(data);
  return (*c)(std::vector<double>(x, x + n));
}

/// `tol[i]` > 0: an absolute step tolerance on coordinate i (the engine's log10 coordinates); all 0:
/// NLopt's own xtol_rel.
TuneResult run_nlopt(nlopt_algorithm alg, const TuneProblem& p, const std::vector<double>& tol) {
  const unsigned n = static_cast<unsigned>(p.x0.size());
  nlopt_opt opt = nlopt_create(alg, n);
  Counted c{&p};
  nlopt_set_min_objective(opt, nlopt_trampoline, &c);
  nlopt_set_lower_bounds(opt, p.lo.data());
  nlopt_set_upper_bounds(opt, p.hi.data());
  // NLopt's xtol_rel is relative to the coordinate, meaningless for u = log10 x near u = 0 (x = 1):
  // a problem with log coordinates stops on absolute steps only, one tolerance per coordinate.
  if (std::any_of(tol.begin(), tol.end(), [](double t) { return t > 0; })) nlopt_set_xtol_abs(opt, tol.data());
  else nlopt_set_xtol_rel(opt, p.xtol_rel);
  nlopt_set_maxeval(opt, p.max_evaluations);
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = 0.1 * (p.hi[i] - p.lo[i]);
  nlopt_set_initial_step(opt, step.data());
  TuneResult r;
  r.x = p.x0;
  for (unsigned i = 0; i < n; ++i) r.x[i] = std::clamp(r.x[i], p.lo[i], p.hi[i]);
  double f = 0;
  const nlopt_result res = nlopt_optimize(opt, r.x.data(), &f);
  nlopt_destroy(opt);
  r.value = f;
  r.evaluations = c.evals;
  r.converged = res > 0;
  r.message = res > 0 ? "converged" : "nlopt stopped with code " + std::to_string(static_cast<int>(res));
  return r;
}

/// Adaptive Nelder–Mead: coefficients scaled with the dimension (Gao & Han, Comput. Optim. Appl.
/// 51 (2012) 259–277), vertices projected on the box; stops when every vertex lies within tol[k] of
/// the best one in every coordinate k, or on the evaluation budget. The first simplex steps 0.1 of
/// each coordinate's range from the start: in log10 coordinates about one decade on the configs'
/// 9–10-decade alpha bounds, far enough to leave a flat start, near enough to keep its basin.
TuneResult run_anms(const TuneProblem& p, const std::vector<double>& tol) {
  const std::size_t n = p.x0.size();
  const double dn = static_cast<double>(n);
  const double alpha = 1.0, beta = 1.0 + 2.0 / dn, gamma = 0.75 - 1.0 / (2.0 * dn), delta = 1.0 - 1.0 / dn;
  Counted c{&p};
  auto clampv = [&](std::vector<double> x) {
    for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], p.lo[i], p.hi[i]);
    return x;
  };
  std::vector<std::vector<double>> s(n + 1, clampv(p.x0));
  for (std::size_t i = 0; i < n; ++i) {
    const double h = 0.1 * (p.hi[i] - p.lo[i]);
    s[i + 1][i] = s[i + 1][i] + h <= p.hi[i] ? s[i + 1][i] + h : s[i + 1][i] - h;
  }
  std::vector<double> f(n + 1);
  for (std::size_t i = 0; i <= n; ++i) f[i] = c(s[i]);
  std::vector<std::size_t> idx(n + 1);
  TuneResult r;
  while (c.evals < p.max_evaluations) {
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    bool small = true;
    for (std::size_t i = 1; i <= n && small; ++i)
      for (std::size_t k = 0; k < n && small; ++k) small = std::abs(s[idx[i]][k] - s[idx[0]][k]) < tol[k];
    if (small) {
      r.converged = true;
      break;
    }
    const std::size_t worst = idx[n];
    std::vector<double> cen(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) cen[k] += s[idx[i]][k] / dn;
    auto along = [&](double t) {
      std::vector<double> x(n);
      for (std::size_t k = 0; k < n; ++k) x[k] = cen[k] + t * (s[worst][k] - cen[k]);
      return clampv(x);
    };
    const auto xr = along(-alpha);
    const double fr = c(xr);
    if (fr < f[idx[0]]) {
      const auto xe = along(-alpha * beta);
      const double fe = c(xe);
      if (fe < fr) { s[worst] = xe; f[worst] = fe; }
      else { s[worst] = xr; f[worst] = fr; }
    } else if (fr < f[idx[n - 1]]) {
      s[worst] = xr; f[worst] = fr;
    } else {
      const bool outside = fr < f[worst];
      const auto xc = along(outside ? -alpha * gamma : gamma);
      const double fc = c(xc);
      if (fc < std::min(fr, f[worst])) {
        s[worst] = xc; f[worst] = fc;
      } else {  // shrink towards the best vertex
        for (std::size_t i = 1; i <= n; ++i) {
          auto& v = s[idx[i]];
          for (std::size_t k = 0; k < n; ++k) v[k] = s[idx[0]][k] + delta * (v[k] - s[idx[0]][k]);
          v = clampv(v);
          f[idx[i]] = c(v);
        }
      }
    }
  }
  const std::size_t best = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
  r.x = s[best];
  r.value = f[best];
  r.evaluations = c.evals;
  r.message = r.converged ? "converged" : "evaluation budget reached";
  return r;
}

/// Gao & Han's ANMS as their published MATLAB function (ANMS.m, 2010) runs it, which the INMED 2014
/// scripts call: no bounds, linear coordinates; first simplex x0 + s·e_i and x0 + s (1 − √(n+1))/n·1
/// with s = min(max(max|x0|, 1), 10); vertices sorted by value (stable) after every step; it stops
/// when no coordinate differs by s·xtol or more between consecutive sorted vertices, or, checked
/// before each step, once more than max_evaluations evaluations were made (a step may overrun it by
/// n + 1). The same moves as run_anms, with that code's acceptance rules: outside contraction kept
/// when not worse than the reflection, inside contraction when better than the worst vertex.
TuneResult run_anms_gao_han(const TuneProblem& p) {
  const std::size_t n = p.x0.size();
  const double dn = static_cast<double>(n);
  const double alpha = 1.0, beta = 1.0 + 2.0 / dn, gamma = 0.75 - 0.5 / dn, delta = 1.0 - 1.0 / dn;
  Counted c{&p};
  double x0max = 0.0;
  for (double x : p.x0) x0max = std::max(x0max, std::abs(x));
  const double step = std::min(std::max(x0max, 1.0), 10.0);
  std::vector<std::vector<double>> s(n + 1, p.x0);
  std::vector<double> f(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    for (std::size_t k = 0; k < n; ++k) s[i][k] += step * (i < n ? (i == k ? 1.0 : 0.0) : (1.0 - std::sqrt(dn + 1.0)) / dn);
    f[i] = c(s[i]);
  }
  const auto sort = [&] {
    std::vector<std::size_t> idx(n + 1);
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    std::vector<std::vector<double>> s2(n + 1);
    std::vector<double> f2(n + 1);
    for (std::size_t i = 0; i <= n; ++i) s2[i] = s[idx[i]], f2[i] = f[idx[i]];
    s.swap(s2), f.swap(f2);
  };
  const auto spread = [&] {
    double m = 0.0;
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t k = 0; k < n; ++k) m = std::max(m, std::abs(s[i][k] - s[i - 1][k]));
    return m;
  };
  sort();
  TuneResult r;
  r.converged = true;
  while (spread() >= step * p.xtol_rel) {
    if (c.evals > p.max_evaluations) {
      r.converged = false;
      break;
    }
    std::vector<double> m(n, 0.0);  // centroid of the n best vertices, summed in order as mean() does
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < n; ++i) m[k] += s[i][k];
      m[k] /= dn;
    }
    const auto point = [&](double a, double b) {  // a m + b x_worst
      std::vector<double> x(n);
      for (std::size_t k = 0; k < n; ++k) x[k] = a * m[k] + b * s[n][k];
      return x;
    };
    const auto shrink = [&] {
      for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t k = 0; k < n; ++k) s[i][k] = s[0][k] + delta * (s[i][k] - s[0][k]);
        f[i] = c(s[i]);
      }
    };
    const auto xr = point(1.0 + alpha, -alpha);
    const double fr = c(xr);
    if (fr < f[0]) {
      const auto xe = point(1.0 + alpha * beta, -alpha * beta);
      const double fe = c(xe);
      if (fe < fr)
        s[n] = xe, f[n] = fe;
      else
        s[n] = xr, f[n] = fr;
    } else if (fr < f[n - 1]) {
      s[n] = xr, f[n] = fr;
    } else if (fr < f[n]) {
      const auto xo = point(1.0 + alpha * gamma, -alpha * gamma);
      const double fo = c(xo);
      if (fo <= fr)
        s[n] = xo, f[n] = fo;
      else
        shrink();
    } else {
      const auto xi = point(1.0 - gamma, gamma);
      const double fi = c(xi);
      if (fi < f[n])
        s[n] = xi, f[n] = fi;
      else
        shrink();
    }
    sort();
  }
  r.x = s[0];
  r.value = f[0];
  r.evaluations = c.evals;
  r.message = r.converged ? "converged" : "evaluation budget reached";
  return r;
}

/// The thesis's second grid stage of the adaptive filters (docs/studies/orientation.md):
/// the anchor is the best grid point among those with the grid's longest filter (coordinate 0); the
/// second stage evaluates every length of long_l with each other coordinate at the anchor's value or
/// up to long_l_steps of its grid values either side. The result is the best point of both stages
/// (the grid's best when no long filter beats it), so a row's per-signal optimum never gets worse.
TuneResult run_long_l(const TuneProblem& p) {
  const std::size_t n = p.x0.size();
  if (p.grid_x.empty() || p.grid_x.size() != p.grid_f.size() || p.long_l.empty())
    throw std::invalid_argument("tuner long_l: needs the grid stage's points and the long_l lengths");
  std::size_t best = 0, anchor = p.grid_x.size();
  double lmax = -INFINITY;
  for (const auto& x : p.grid_x) lmax = std::max(lmax, x[0]);
  for (std::size_t g = 0; g < p.grid_x.size(); ++g) {
    if (p.grid_f[g] < p.grid_f[best]) best = g;
    if (p.grid_x[g][0] == lmax && (anchor == p.grid_x.size() || p.grid_f[g] < p.grid_f[anchor])) anchor = g;
  }
  TuneResult r;
  r.x = p.grid_x[best];
  r.value = p.grid_f[best];
  if (!std::isfinite(p.grid_f[anchor])) {  // every point at the longest grid filter failed
    r.message = "no finite grid value at the longest filter: second stage skipped";
    return r;
  }
  // Each other coordinate's candidates: its grid values within long_l_steps of the anchor's.
  std::vector<std::vector<double>> cand(n);
  for (std::size_t k = 1; k < n; ++k) {
    std::vector<double> v;
    for (const auto& x : p.grid_x) v.push_back(x[k]);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    const auto i = static_cast<std::ptrdiff_t>(std::lower_bound(v.begin(), v.end(), p.grid_x[anchor][k]) - v.begin());
    const auto s = static_cast<std::ptrdiff_t>(p.long_l_steps);
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - s);
         j <= std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(v.size()) - 1, i + s); ++j)
      cand[k].push_back(v[static_cast<std::size_t>(j)]);
  }
  Counted c{&p};
  std::vector<std::size_t> pos(n, 0);
  for (const double L : p.long_l) {
    std::fill(pos.begin(), pos.end(), 0);
    std::vector<std::vector<double>> xs;  // this length's points, evaluated together
    while (true) {                        // the cartesian product of the other coordinates' candidates, last fastest
      std::vector<double>& x = xs.emplace_back(n);
      x[0] = L;
      for (std::size_t k = 1; k < n; ++k) x[k] = cand[k][pos[k]];
      std::size_t k = n - 1;  // next combination: the last coordinate first, carrying leftwards
      for (; k >= 1; --k) {
        if (++pos[k] < cand[k].size()) break;
        pos[k] = 0;
      }
      if (k == 0) break;
    }
    const std::vector<double> fs = c.many(xs);
    for (std::size_t i = 0; i < xs.size(); ++i)
      if (fs[i] < r.value) r.x = xs[i], r.value = fs[i];
  }
  r.evaluations = c.evals;
  r.converged = true;
  r.message = "second stage done";
  return r;
}

struct ResidualFunctor {
  const TuneProblem* p;
  int* evals;
  std::size_t m;
  bool operator()(double const* const* params, double* residuals) const {
    ++*evals;
    std::vector<double> x(params[0], params[0] + p->x0.size());
    const std::vector<double> r = p->residuals(x);
    if (r.size() != m) return false;
    std::copy(r.begin(), r.end(), residuals);
    return true;
  }
};

TuneResult run_ceres(bool lm, const TuneProblem& p) {
  TuneProblem q = p;
  std::vector<double> x = p.x0;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], p.lo[i], p.hi[i]);
  // No residual vector (a study without per-sample errors, or a metric with no scored sample): the
  // square root of the objective is the one residual. Ceres aborts the process on zero residuals.
  if (!q.residuals || q.residuals(x).empty())
    q.residuals = [&p](const std::vector<double>& u) { return std::vector<double>{std::sqrt(std::max(0.0, p.objective(u)))}; };
  const std::size_t m = q.residuals(x).size();
  int evals = 1;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<ResidualFunctor>(new ResidualFunctor{&q, &evals, m});
  cost->AddParameterBlock(static_cast<int>(x.size()));
  cost->SetNumResiduals(static_cast<int>(m));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  for (std::size_t i = 0; i < x.size(); ++i) {
    problem.SetParameterLowerBound(x.data(), static_cast<int>(i), p.lo[i]);
    problem.SetParameterUpperBound(x.data(), static_cast<int>(i), p.hi[i]);
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.num_threads = 1;
  o.max_num_iterations = std::max(1, p.max_evaluations / static_cast<int>(x.size() + 1));
  o.logging_type = ceres::SILENT;
  if (!lm) {  // Gauss–Newton as docs/studies/orientation.md#tuners defines it: LM whose damping never binds
    o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    o.initial_trust_region_radius = 1e12;
    o.max_trust_region_radius = 1e16;
    o.min_lm_diagonal = 1e-32;
    o.max_lm_diagonal = 1e-32;
  }
  ceres::Solver::Summary s;
  ceres::Solve(o, &problem, &s);
  TuneResult r;
  r.x = x;
  r.value = p.objective(x);
  r.evaluations = evals;
  r.converged = s.termination_type == ceres::CONVERGENCE;
  r.message = s.message;
  return r;
}

/// x = 10^u on the log10 coordinates; the start and both bounds map back exactly (a start is a grid
/// point or another row's optimum: one ulp off, "never worse than the start" would fail by rounding).
struct Log10Map {
  const TuneProblem* p;
  std::vector<double> u0, ulo, uhi;
  std::vector<double> x(const std::vector<double>& u) const {
    std::vector<double> v = u;
    for (std::size_t k = 0; k < u.size(); ++k) {
      if (!p->log10[k]) continue;
      if (u[k] == u0[k]) v[k] = std::clamp(p->x0[k], p->lo[k], p->hi[k]);
      else if (u[k] <= ulo[k]) v[k] = p->lo[k];
      else if (u[k] >= uhi[k]) v[k] = p->hi[k];
      else v[k] = std::clamp(std::pow(10.0, u[k]), p->lo[k], p->hi[k]);
    }
    return v;
  }
};

TuneResult run_in_space(const std::string& name, const TuneProblem& p) {
  const std::size_t n = p.x0.size();
  std::vector<double> tol(n, 0.0);  // anms: a linear coordinate's tolerance is relative to its range
  for (std::size_t k = 0; k < n; ++k) tol[k] = p.xtol_rel * (p.log10.empty() || !p.log10[k] ? p.hi[k] - p.lo[k] : 1.0 / std::log(10.0));
  std::vector<double> nl_tol(n, 0.0);
  if (!p.log10.empty() && std::find(p.log10.begin(), p.log10.end(), true) != p.log10.end()) nl_tol = tol;
  if (name == "nelder_mead") return run_nlopt(NLOPT_LN_NELDERMEAD, p, nl_tol);
  if (name == "subplex") return run_nlopt(NLOPT_LN_SBPLX, p, nl_tol);
  if (name == "bobyqa") return run_nlopt(NLOPT_LN_BOBYQA, p, nl_tol);
  if (name == "anms") return run_anms(p, tol);
  if (name == "gauss_newton") return run_ceres(false, p);
  if (name == "lm") return run_ceres(true, p);
  throw std::invalid_argument("'" + name + "' is not a continuous tuner (known: " + tuner_names() + ")");
}

}  // namespace

bool log10_space(double lo, double hi) { return lo > 0.0 && hi >= 100.0 * lo; }

bool tuner_is_unconstrained(const std::string& name) { return name == "anms_gao_han" || name == "long_l"; }

bool is_tuner(const std::string& name) {
  for (const auto& [n, d] : list())
    if (n == name) return true;
  return false;
}

std::string tuner_names() {
  std::string s;
  for (const auto& [n, d] : list()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::vector<std::pair<std::string, std::string>> tuner_list() { return list(); }

TuneResult run_tuner(const std::string& name, const TuneProblem& p) {
  if (p.x0.empty() || p.lo.size() != p.x0.size() || p.hi.size() != p.x0.size())
    throw std::invalid_argument("tuner " + name + ": x0, lo and hi must have the same non-zero size");
  if (name == "anms_gao_han") return run_anms_gao_han(p);
  if (name == "long_l") return run_long_l(p);
  if (!p.log10.empty() && p.log10.size() != p.x0.size())
    throw std::invalid_argument("tuner " + name + ": log10 must be empty or have one flag per coordinate");
  if (std::find(p.log10.begin(), p.log10.end(), true) == p.log10.end()) return run_in_space(name, p);
  for (std::size_t k = 0; k < p.x0.size(); ++k)
    if (p.log10[k] && !(p.lo[k] > 0.0))
      throw std::invalid_argument("tuner " + name + ": a log10 coordinate needs a positive lower bound");
  Log10Map map{&p, p.x0, p.lo, p.hi};
  TuneProblem q = p;  // the same problem in u: the tolerances keep their meaning (see TuneProblem)
  for (std::size_t k = 0; k < p.x0.size(); ++k) {
    if (!p.log10[k]) continue;
    map.u0[k] = q.x0[k] = std::log10(std::clamp(p.x0[k], p.lo[k], p.hi[k]));
    map.ulo[k] = q.lo[k] = std::log10(p.lo[k]);
    map.uhi[k] = q.hi[k] = std::log10(p.hi[k]);
  }
  q.objective = [&](const std::vector<double>& u) { return p.objective(map.x(u)); };
  if (p.residuals) q.residuals = [&](const std::vector<double>& u) { return p.residuals(map.x(u)); };
  TuneResult r = run_in_space(name, q);
  r.x = map.x(r.x);
  return r;
}

}  // namespace imubench::engine
