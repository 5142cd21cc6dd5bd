#include "experiments/engine/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <numeric>
#include <stdexcept>

#include "experiments/engine/seeds.hpp"

namespace imubench::engine::stats {

namespace {

__extension__ using u128 = unsigned __int128;

/// SplitMix64's stream (seeds.hpp) and an unbiased index below n by Lemire's multiply-and-reject
/// (ACM TOMACS 2019), so the resamples are the same on every platform (no std distribution).
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    const std::uint64_t x = splitmix64(state_);
    state_ += 0x9E3779B97F4A7C15ull;
    return x;
  }
  std::size_t below(std::uint64_t n) {
    u128 m = static_cast<u128>(next()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t floor = -n % n;
      while (low < floor) {
        m = static_cast<u128>(next()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::size_t>(m >> 64);
  }

 private:
  std::uint64_t state_;
};

const boost::math::normal kNormal;

double normal_cdf(double z) { return boost::math::cdf(kNormal, z); }
double normal_quantile(double p) { return boost::math::quantile(kNormal, p); }

}  // namespace

double quantile_sorted(const std::vector<double>& s, double q) {
  if (s.empty()) return NAN;
  const double h = q * static_cast<double>(s.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= s.size()) return s.back();
  return s[lo] + (h - static_cast<double>(lo)) * (s[lo + 1] - s[lo]);
}

Spread median_iqr(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return {quantile_sorted(x, 0.5), quantile_sorted(x, 0.25), quantile_sorted(x, 0.75)};
}

Interval bootstrap_mean_ci(const std::vector<double>& x, std::uint64_t seed, std::size_t resamples, double level) {
  const std::size_t n = x.size();
  if (n < 2 || resamples == 0) return {};
  const double sum = std::accumulate(x.begin(), x.end(), 0.0);
  const double mean = sum / static_cast<double>(n);
  if (std::all_of(x.begin(), x.end(), [&](double v) { return v == x.front(); })) return {x.front(), x.front()};
  Stream rng(seed);
  std::vector<double> means(resamples);
  for (auto& m : means) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += x[rng.below(n)];
    m = s / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  // Bias: the share of resampled means below the mean, a tie counted half (scipy's percentile of score).
  const auto below = static_cast<double>(std::lower_bound(means.begin(), means.end(), mean) - means.begin());
  const auto at_or_below = static_cast<double>(std::upper_bound(means.begin(), means.end(), mean) - means.begin());
  const double half = 0.5 / static_cast<double>(resamples);  // the share is never 0 or 1: z0 stays finite
  const double z0 = normal_quantile(std::clamp((below + at_or_below) * half, half, 1.0 - half));
  // Acceleration: the skewness of the jackknife means.
  double num = 0.0, den = 0.0;
  std::vector<double> jack(n);
  for (std::size_t i = 0; i < n; ++i) jack[i] = (sum - x[i]) / static_cast<double>(n - 1);
  const double jack_mean = std::accumulate(jack.begin(), jack.end(), 0.0) / static_cast<double>(n);
  for (double j : jack) {
    const double d = jack_mean - j;
    num += d * d * d;
    den += d * d;
  }
  const double a = den > 0.0 ? num / (6.0 * std::pow(den, 1.5)) : 0.0;
  const double z_lo = normal_quantile((1.0 - level) / 2.0);
  auto end = [&](double z) {
    const double t = z0 + z;
    return quantile_sorted(means, normal_cdf(z0 + t / (1.0 - a * t)));
  };
  return {end(z_lo), end(-z_lo)};
}

SignedRank wilcoxon_signed_rank(const std::vector<double>& d_all) {
  SignedRank out;
  std::vector<double> d;
  bool zeros = false;
  for (double v : d_all) {
    if (v == 0.0)
      zeros = true;
    else
      d.push_back(v);
  }
  out.n = d.size();
  if (d.empty()) {
    out.statistic = 0.0;
    out.p = d_all.empty() ? NAN : 1.0;
    return out;
  }
  std::vector<double> mag(d.size());
  std::transform(d.begin(), d.end(), mag.begin(), [](double v) { return std::abs(v); });
  const std::vector<double> r = average_ranks(mag);
  double r_plus = 0.0, r_minus = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) (d[i] > 0 ? r_plus : r_minus) += r[i];
  out.statistic = std::min(r_plus, r_minus);
  std::vector<double> sorted = mag;
  std::sort(sorted.begin(), sorted.end());
  const bool ties = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
  const std::size_t n = d.size();
  const double total = static_cast<double>(n) * static_cast<double>(n + 1) / 2.0;
  if (n <= 50 && !zeros && !ties) {
    // counts[s]: sign patterns whose positive ranks sum to s; 2^50 < 2^53, exact in a double.
    const auto max_sum = static_cast<std::size_t>(total);
    std::vector<double> counts(max_sum + 1, 0.0);
    counts[0] = 1.0;
    for (std::size_t k = 1; k <= n; ++k)
      for (std::size_t s = max_sum; s >= k; --s) counts[s] += counts[s - k];
    const auto rp = static_cast<std::size_t>(std::llround(r_plus));
    const double all = std::ldexp(1.0, static_cast<int>(n));
    const double le = std::accumulate(counts.begin(), counts.begin() + static_cast<long>(rp) + 1, 0.0) / all;
    const double ge = std::accumulate(counts.begin() + static_cast<long>(rp), counts.end(), 0.0) / all;
    out.p = std::min(1.0, 2.0 * std::min(le, ge));
    out.exact = true;
    return out;
  }
  double var = static_cast<double>(n) * static_cast<double>(n + 1) * static_cast<double>(2 * n + 1);
  for (std::size_t i = 0; i < sorted.size();) {  // tie correction: Σ t(t² − 1) / 2 over tied groups
    std::size_t j = i;
    while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
    const auto t = static_cast<double>(j - i);
    var -= 0.5 * t * (t * t - 1.0);
    i = j;
  }
  const double z = (out.statistic - total / 2.0) / std::sqrt(var / 24.0);
  out.p = std::min(1.0, 2.0 * normal_cdf(-std::abs(z)));
  return out;
}

std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(p.size(), NAN);
  double running = 0.0;
  const std::size_t m = order.size();
  for (std::size_t j = 0; j < m; ++j) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - j) * p[order[j]]));
    out[order[j]] = running;
  }
  return out;
}

std::vector<double> holm(const std::vector<SignedRank>& tests) {
  std::vector<double> p;
  for (const SignedRank& t : tests) p.push_back(t.n == 0 ? NAN : t.p);
  std::vector<double> out = holm(p);
  for (std::size_t i = 0; i < tests.size(); ++i)
    if (tests[i].n == 0 && std::isfinite(tests[i].p)) out[i] = 1.0;
  return out;
}

std::vector<double> average_ranks(const std::vector<double>& x) {
  std::vector<std::size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j < idx.size() && x[idx[j]] == x[idx[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) r[idx[k]] = rank;
    i = j;
  }
  return r;
}

Friedman friedman_nemenyi(const std::vector<std::vector<double>>& values, bool larger_is_better, double alpha) {
  Friedman f;
  f.blocks = values.size();
  f.methods = values.empty() ? 0 : values.front().size();
  if (f.blocks == 0 || f.methods < 2) throw std::invalid_argument("friedman: needs at least one block of two or more methods");
  const auto k = static_cast<double>(f.methods), n = static_cast<double>(f.blocks);
  std::vector<double> rank_sum(f.methods, 0.0);
  double ties = 0.0;
  for (const auto& block : values) {
    if (block.size() != f.methods) throw std::invalid_argument("friedman: every block needs one value per method");
    std::vector<double> v = block;
    if (larger_is_better)
      for (double& x : v) x = -x;
    const std::vector<double> r = average_ranks(v);
    for (std::size_t m = 0; m < f.methods; ++m) rank_sum[m] += r[m];
    std::sort(v.begin(), v.end());
    for (std::size_t i = 0; i < v.size();) {
      std::size_t j = i;
      while (j < v.size() && v[j] == v[i]) ++j;
      const auto t = static_cast<double>(j - i);
      ties += t * (t * t - 1.0);
      i = j;
    }
  }
  double ss = 0.0;
  for (std::size_t m = 0; m < f.methods; ++m) {
    f.average_rank.push_back(rank_sum[m] / n);
    ss += rank_sum[m] * rank_sum[m];
  }
  const double c = 1.0 - ties / (k * (k * k - 1.0) * n);
  if (c > 0.0) {
    f.chi2 = (12.0 / (n * k * (k + 1.0)) * ss - 3.0 * n * (k + 1.0)) / c;
    f.p = boost::math::cdf(boost::math::complement(boost::math::chi_squared(k - 1.0), std::max(0.0, f.chi2)));
  } else {  // every method tied on every block
    f.chi2 = 0.0;
    f.p = 1.0;
  }
  f.q_alpha = studentized_range_quantile(1.0 - alpha, f.methods) / std::sqrt(2.0);
  f.cd = f.q_alpha * std::sqrt(k * (k + 1.0) / (6.0 * n));
  return f;
}

double studentized_range_quantile(double p, std::size_t k) {
  if (k < 2 || !(p > 0.0 && p < 1.0)) throw std::invalid_argument("studentized_range_quantile: needs k >= 2 and 0 < p < 1");
  const auto km1 = static_cast<double>(k - 1);
  auto cdf = [&](double q) {
    auto integrand = [&](double z) {
      const double w = normal_cdf(z) - normal_cdf(z - q);
      return w > 0.0 ? boost::math::pdf(kNormal, z) * std::pow(w, km1) : 0.0;
    };
    // φ(z) < 1e-18 beyond |z| = 9: the integrand lives in [−9, 9 + q].
    return static_cast<double>(k) * boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, -9.0, 9.0 + q, 15, 1e-13);
  };
  // A bracket about the root (tiny q makes the integral tiny and the relative tolerance costly).
  double lo = 1.0, hi = 8.0;
  while (cdf(lo) > p) lo /= 2.0;
  while (cdf(hi) < p) hi *= 2.0;
  std::uintmax_t iterations = 200;
  const auto r = boost::math::tools::toms748_solve([&](double q) { return cdf(q) - p; }, lo, hi,
                                                   boost::math::tools::eps_tolerance<double>(48), iterations);
  return 0.5 * (r.first + r.second);
}

double kendall_tau_b(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("kendall_tau_b: x and y differ in length");
  const std::size_t n = x.size();
  double s = 0.0, tied_x = 0.0, tied_y = 0.0, pairs = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      pairs += 1.0;
      if (dx == 0.0) tied_x += 1.0;
      if (dy == 0.0) tied_y += 1.0;
      if (dx != 0.0 && dy != 0.0) s += (dx > 0) == (dy > 0) ? 1.0 : -1.0;
    }
  const double den = std::sqrt((pairs - tied_x) * (pairs - tied_y));
  return den > 0.0 ? s / den : NAN;
}

}  // namespace imubench::engine::stats
