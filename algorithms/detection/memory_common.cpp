#include "algorithms/detection/memory_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "algorithms/detection/detection_input.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace imubench::detection {

namespace {

constexpr std::size_t kRestart = 4096;

inline double dist(double a, double b) { return std::abs(a - b); }
inline double dist(const Vec3& a, const Vec3& b) { return (a - b).norm(); }

template <class P>
std::vector<double> mbgtd_sum_impl(const std::vector<P>& x, std::size_t n_req) {
  const std::size_t len = x.size();
  if (len == 0) return {};
  if (n_req < 2) throw std::invalid_argument("mbgtd: window must be >= 2");
  const std::size_t n = effective_window(n_req, len);
  const std::size_t m = len - n + 1;
  std::vector<double> v(m);
  // S[J]: split before absolute index J (before = [s, J-1], after = [J, s+N-1]), J in (s, s+N-1].
  std::vector<double> split(len + 1, 0.0);
  auto recompute = [&](std::size_t s) {
    const std::size_t e = s + n - 1;
    double acc = 0.0;
    for (std::size_t q = s + 1; q <= e; ++q) acc += dist(x[s], x[q]);
    split[s + 1] = acc;
    for (std::size_t j = s + 1; j < e; ++j) {
      double left = 0.0, right = 0.0;
      for (std::size_t p = s; p < j; ++p) left += dist(x[p], x[j]);
      for (std::size_t q = j + 1; q <= e; ++q) right += dist(x[j], x[q]);
      split[j + 1] = split[j] - left + right;
    }
  };
  for (std::size_t s = 0; s < m; ++s) {
    if (s == 0 || s % kRestart == 0) {
      recompute(s);
    } else {
      // Slide [s-1, s+N-2] -> [s, s+N-1]: drop `old`, add `nw`; each kept split keeps its index.
      const std::size_t old = s - 1, nw = s + n - 1;
      double suf = 0.0;  // sum_{q in [J, nw-1]} d(old, q)
      for (std::size_t j = nw - 1; j >= s + 1; --j) {
        suf += dist(x[old], x[j]);
        split[j] -= suf;
      }
      double pre = 0.0;  // sum_{p in [s, J-1]} d(p, nw)
      for (std::size_t j = s + 1; j <= nw; ++j) {
        pre += dist(x[j - 1], x[nw]);
        if (j < nw) split[j] += pre;
      }
      split[nw] = pre;
    }
    double best = 0.0;
    for (std::size_t j = s + 1; j <= s + n - 1; ++j) best = std::max(best, split[j]);
    v[s] = best;
  }
  return v;
}

template <class P>
std::vector<double> mbgtd_norm_impl(const std::vector<P>& x, std::size_t n_req, MbgtdNorm norm) {
  const std::size_t len = x.size();
  if (len == 0) return {};
  if (n_req < 2) throw std::invalid_argument("mbgtd: window must be >= 2");
  const std::size_t n = effective_window(n_req, len);
  const std::size_t m = len - n + 1;
  std::vector<double> v(m);
  std::vector<double> d(n * n), suf((n + 1) * n);  // suf[p*(n+1)+j] = sum_{q>=j} d(p,q) (0-based)
  const double nd = static_cast<double>(n);
  for (std::size_t s = 0; s < m; ++s) {
    for (std::size_t p = 0; p < n; ++p) {
      d[p * n + p] = 0.0;
      for (std::size_t q = p + 1; q < n; ++q) d[p * n + q] = d[q * n + p] = dist(x[s + p], x[s + q]);
    }
    for (std::size_t p = 0; p < n; ++p) {
      suf[p * (n + 1) + n] = 0.0;
      for (std::size_t j = n; j-- > 0;) suf[p * (n + 1) + j] = suf[p * (n + 1) + j + 1] + d[p * n + j];
    }
    double best = 0.0;
    if (norm == MbgtdNorm::mean) {
      // 0-based: before [i, j-1], after [j, n-1]; sizes (j-i), (n-j).
      for (std::size_t j = 1; j < n; ++j) {
        double cum = 0.0;
        for (std::size_t i = j; i-- > 0;) {
          cum += suf[i * (n + 1) + j];
          best = std::max(best, cum / (static_cast<double>(j - i) * static_cast<double>(n - j)));
        }
      }
    } else {
      // pyshoe (0-based): before [0, S], after [t, n-1], S < t, divided by (t-S)(n-t+1).
      for (std::size_t t = 1; t < n; ++t) {
        double cum = 0.0;
        for (std::size_t sp = 0; sp < t; ++sp) {
          cum += suf[sp * (n + 1) + t];
          best = std::max(best, cum / (static_cast<double>(t - sp) * (nd - static_cast<double>(t) + 1.0)));
        }
      }
    }
    v[s] = best;
  }
  return v;
}

// Product of positive factors kept as mantissa * 2^exponent, so that long products neither
// underflow nor overflow; log() at the end.
struct LogProduct {
  double mant = 1.0;
  long exp2 = 0;
  void mul(double f) {
    if (f < 1e-150) {  // a tiny factor (narrow kernel) would underflow the product before the check
      int e = 0;
      f = std::frexp(f, &e);
      exp2 += e;
    }
    mant *= f;
    if (mant < 1e-150 || mant > 1e150) {
      int e = 0;
      mant = std::frexp(mant, &e);
      exp2 += e;
    }
  }
  double log() const { return std::log(mant) + static_cast<double>(exp2) * std::numbers::ln2; }
  /// Canonical form mant in [0.5, 1) so that products compare without a log.
  void canonical() {
    int e = 0;
    mant = std::frexp(mant, &e);
    exp2 += e;
  }
  bool less(const LogProduct& o) const { return exp2 != o.exp2 ? exp2 < o.exp2 : mant < o.mant; }
};

// Kernel ring: w(p, q) for absolute indices p, q in the current buffer, row p mod N. Each row is
// stored twice over (columns q mod N and q mod N + N), so that the buffer starting at s reads row p
// as one contiguous run: row(p, s)[c] = w(p, s + c), with no copy and no modulo in inner loops.
class KernelRing {
 public:
  KernelRing(const std::vector<double>& x, std::size_t n, double lambda)
      : x_(x), n_(n), inv2l2_(0.5 / (lambda * lambda)), w_(2 * n * n), e_(n * n) {}
  void fill(std::size_t s) {
    for (std::size_t p = s; p < s + n_; ++p)
      for (std::size_t q = p; q < s + n_; ++q) set(p, q);
  }
  void add(std::size_t nw, std::size_t s) {
    for (std::size_t p = s; p <= nw; ++p) set(p, nw);
  }
  double w(std::size_t p, std::size_t q) const { return w_[(p % n_) * 2 * n_ + q % n_]; }
  const double* row(std::size_t p, std::size_t s) const { return &w_[(p % n_) * 2 * n_ + s % n_]; }
  /// exponent d^2 / (2 lambda^2) (for log-sum-exp when the kernel underflows)
  double e(std::size_t p, std::size_t q) const { return e_[(p % n_) * n_ + q % n_]; }

 private:
  void set(std::size_t p, std::size_t q) {
    const double dd = x_[p] - x_[q];
    const double ex = dd * dd * inv2l2_;
    const double val = std::exp(-ex);
    const std::size_t pm = p % n_, qm = q % n_;
    w_[pm * 2 * n_ + qm] = w_[pm * 2 * n_ + qm + n_] = val;
    w_[qm * 2 * n_ + pm] = w_[qm * 2 * n_ + pm + n_] = val;
    e_[pm * n_ + qm] = e_[qm * n_ + pm] = ex;
  }
  const std::vector<double>& x_;
  std::size_t n_;
  double inv2l2_;
  std::vector<double> w_, e_;
};

// log of the kernel mean over k in [k0, k1] of row l, by log-sum-exp (used where the mean underflows).
double log_mean_lse(const KernelRing& kr, std::size_t l, std::size_t k0, std::size_t k1) {
  double mn = std::numeric_limits<double>::infinity();
  for (std::size_t k = k0; k <= k1; ++k) mn = std::min(mn, kr.e(l, k));
  double sum = 0.0;
  for (std::size_t k = k0; k <= k1; ++k) sum += std::exp(-(kr.e(l, k) - mn));
  return -mn + std::log(sum) - std::log(static_cast<double>(k1 - k0 + 1));
}

// prod[k] *= f[k] for the factors f[k] >= 1e-150; true when some factor was smaller (zero, tiny or
// NaN: left to the caller's exact path) or some product fell below 1e-150 (to renormalise). Two
// lanes in SSE2 (the compiler keeps the blend and the flag reduction scalar); the same IEEE
// products as the scalar tail.
bool multiply_plain(double* prod, const double* f, std::size_t n) {
  std::size_t k = 0;
  bool flag = false;
#if defined(__SSE2__)
  const __m128d tiny = _mm_set1_pd(1e-150), one = _mm_set1_pd(1.0);
  __m128d bad = _mm_setzero_pd();
  for (; k + 2 <= n; k += 2) {
    const __m128d b = _mm_loadu_pd(f + k);
    const __m128d ok = _mm_cmpge_pd(b, tiny);
    const __m128d p = _mm_mul_pd(_mm_loadu_pd(prod + k), _mm_or_pd(_mm_and_pd(ok, b), _mm_andnot_pd(ok, one)));
    _mm_storeu_pd(prod + k, p);
    bad = _mm_or_pd(bad, _mm_or_pd(_mm_cmpnge_pd(b, tiny), _mm_cmplt_pd(p, tiny)));
  }
  flag = _mm_movemask_pd(bad) != 0;
#endif
  for (; k < n; ++k) {
    const bool ok = f[k] >= 1e-150;
    prod[k] *= ok ? f[k] : 1.0;
    flag = flag || !ok || prod[k] < 1e-150;
  }
  return flag;
}

// Kernel means below this are taken by log-sum-exp: their terms may be subnormal (imprecise) or zero.
constexpr double kLseBelow = 1e-280;

void check_mbcd(std::size_t n, double lambda) {
  if (n < 2) throw std::invalid_argument("mbcd: window must be >= 2");
  if (!(lambda > 0.0)) throw std::invalid_argument("mbcd: lambda must be > 0");
}

}  // namespace

std::vector<double> mbgtd_sum(const std::vector<double>& x, std::size_t n) { return mbgtd_sum_impl(x, n); }
std::vector<double> mbgtd_sum(const std::vector<Vec3>& x, std::size_t n) { return mbgtd_sum_impl(x, n); }
std::vector<double> mbgtd_statistic(const std::vector<double>& x, std::size_t n, MbgtdNorm norm) {
  return norm == MbgtdNorm::sum ? mbgtd_sum_impl(x, n) : mbgtd_norm_impl(x, n, norm);
}
std::vector<double> mbgtd_statistic(const std::vector<Vec3>& x, std::size_t n, MbgtdNorm norm) {
  return norm == MbgtdNorm::sum ? mbgtd_sum_impl(x, n) : mbgtd_norm_impl(x, n, norm);
}

// Kernel sums are accumulated by additions only (never as differences of prefix sums), because with
// a small bandwidth a difference of two sums near 1 would lose the tiny kernel values.
// mbcd, published form, in O(N^2) per buffer. The denominator of a split pair (i, j), the product
// over l in [j, buffer end] of the before-mean B_l(i, j) = mean_{k in [i, j-1]} w(l, k), depends on
// absolute sample indices only, not on where the buffer starts: each new sample multiplies one factor
// into every live pair, and pairs whose i falls before the buffer start are dropped. Only the
// numerator (its after-means end at the buffer end) is rebuilt per buffer, also in O(N^2). Every
// sum and product is formed in a fixed order (before-sums with k descending, factors with l
// ascending, LogProduct renormalisation after each factor); the brute-force tests in long double
// (tests/detection/test_memory.cpp) bound the rounding.
namespace {

/// The published MBCD statistic's state over the buffers of one signal (see mbcd_published).
class MbcdPublished {
 public:
  MbcdPublished(const std::vector<double>& x, std::size_t n, double lambda)
      : n_(n),
        kr_(x, n, lambda),
        mant_(n * n, 1.0),
        extra_(n * n, 0.0),
        exp2_(n * n, 0),
        slow_(n * n, 0),
        lse_(n * n, 0),
        row_slow_(n, 0),
        inv_(n + 1, 0.0),
        c_(n + 1),
        bf_(n),
        after_(n),
        at_(n * n),
        num_m_(n),
        num_x_(n),
        log_num_(n),
        fast_min_(n),
        num_e_(n),
        slow_min_(n),
        have_slow_(n),
        rsum_(n, 0.0) {
    kr_.fill(0);
    for (std::size_t d = 1; d <= n; ++d) inv_[d] = 1.0 / static_cast<double>(d);
    rsum_[0] = 0.0 + kr_.w(0, 0);
    for (std::size_t le = 1; le + 1 < n; ++le) add_row(0, le);
  }

  /// The statistic of the buffer starting at sample s (called for s = 0, 1, ... in order).
  double next(std::size_t s) {
    if (s > 0) kr_.add(s + n_ - 1, s);
    add_row(s, n_ - 1);
    numerators(s);
    return statistic(s);
  }

 private:
  void mark_slow(std::size_t slot, std::size_t idx) {
    if (slow_[idx] == 0) ++row_slow_[slot];
    slow_[idx] = 1;
  }

  /// Multiplies the before-means of row e = s + le into every pair (i, j), s <= i < j <= e, and
  /// adds row e's column to the row sums.
  void add_row(std::size_t s, std::size_t le) {
    const std::size_t n = n_, e = s + le;
    const double* wrow = kr_.row(e, s);
    for (std::size_t r = 0; r < le; ++r) rsum_[(s + r) % n] += wrow[r];
    rsum_[e % n] = 0.0 + wrow[le];
    std::fill(c_.begin(), c_.begin() + static_cast<std::ptrdiff_t>(le + 1), 0.0);
    for (std::size_t i = le; i-- > 0;) {
      const std::size_t slot = (s + i) % n, base = slot * n, cnt = le - i;
      if (i + 1 == le) {  // a new row: its slot last held a dropped row
        std::fill_n(&mant_[base], n, 1.0);
        std::fill_n(&exp2_[base], n, 0L);
        std::fill_n(&extra_[base], n, 0.0);
        std::fill_n(&slow_[base], n, std::uint8_t{0});
        std::fill_n(&lse_[base], n, std::uint8_t{0});
        row_slow_[slot] = 0;
      }
      const double wi = wrow[i];
      double* cc = &c_[i + 1];
      double* pm = &mant_[base];
      for (std::size_t k = 0; k < cnt; ++k) cc[k] += wi;  // c[j] = sum_{k' = j-1 down to i} w(e, k')
      for (std::size_t k = 0; k < cnt; ++k) bf_[k] = cc[k] * inv_[k + 1];
      // factors are <= 1 (up to rounding): products never need the overflow check
      if (!multiply_plain(pm, bf_.data(), cnt)) continue;
      for (std::size_t k = 0; k < cnt; ++k) {
        const double b = bf_[k];
        if (!(b >= kLseBelow)) {
          extra_[base + k] += log_mean_lse(kr_, e, s + i, s + i + k);
          lse_[base + k] = 1;
          mark_slow(slot, base + k);
          continue;
        }
        if (b < 1e-150) {
          int eb = 0;
          pm[k] *= std::frexp(b, &eb);
          exp2_[base + k] += eb;
          mark_slow(slot, base + k);
        }
        if (pm[k] < 1e-150) {
          int ex = 0;
          pm[k] = std::frexp(pm[k], &ex);
          exp2_[base + k] += ex;
          mark_slow(slot, base + k);
        }
      }
    }
  }

  /// Numerators, 0-based: after [j, n-1]. after[l] for l >= j extends row l by column j (the
  /// kernel is symmetric, so row j's entry l is w(l, j)); the factor after[l] / (n - j) goes to
  /// at[l * n + j] so that the products run over every j at once with l ascending.
  void numerators(std::size_t s) {
    const std::size_t n = n_;
    std::fill(after_.begin(), after_.end(), 0.0);
    for (std::size_t j = n - 1; j >= 1; --j) {
      const double* wj = kr_.row(s + j, s);
      for (std::size_t l = j + 1; l < n; ++l) after_[l] += wj[l];
      after_[j] = rsum_[(s + j) % n];
      const double inv_na = inv_[n - j];  // a reciprocal: one rounding more than a division, no divide per factor
      for (std::size_t l = j; l < n; ++l) at_[l * n + j] = after_[l] * inv_na;
    }
    std::fill(num_m_.begin(), num_m_.end(), 1.0);
    std::fill(num_e_.begin(), num_e_.end(), 0L);
    std::fill(num_x_.begin(), num_x_.end(), 0.0);
    for (std::size_t l = 1; l < n; ++l) {
      const double* a = &at_[l * n];
      if (!multiply_plain(&num_m_[1], &a[1], l)) continue;
      for (std::size_t j = 1; j <= l; ++j) {
        if (!(a[j] >= kLseBelow)) {
          num_x_[j] += log_mean_lse(kr_, s + l, s + j, s + n - 1);
          continue;
        }
        if (a[j] < 1e-150) {
          int ea = 0;
          num_m_[j] *= std::frexp(a[j], &ea);
          num_e_[j] += ea;
        }
        if (num_m_[j] < 1e-150) {
          int ex = 0;
          num_m_[j] = std::frexp(num_m_[j], &ex);
          num_e_[j] += ex;
        }
      }
    }
    for (std::size_t j = 1; j < n; ++j) log_num_[j] = std::log(num_m_[j]) + static_cast<double>(num_e_[j]) * std::numbers::ln2 + num_x_[j];
  }

  /// T = max_j [log_num(j) - log min_i den(i, j)], one log per j; pairs with log-sum-exp terms are
  /// taken one by one.
  double statistic(std::size_t s) {
    const std::size_t n = n_;
    double best = -std::numeric_limits<double>::infinity();
    std::fill(fast_min_.begin(), fast_min_.end(), std::numeric_limits<double>::infinity());
    std::fill(have_slow_.begin(), have_slow_.end(), std::uint8_t{0});
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const std::size_t slot = (s + i) % n, base = slot * n, cnt = n - 1 - i;
      const double* pm = &mant_[base];
      double* fm = &fast_min_[i + 1];
      if (row_slow_[slot] == 0) {
        for (std::size_t k = 0; k < cnt; ++k) fm[k] = std::min(fm[k], pm[k]);
        continue;
      }
      for (std::size_t k = 0; k < cnt; ++k) {
        const std::size_t j = i + 1 + k;
        if (slow_[base + k] == 0) {
          fm[k] = std::min(fm[k], pm[k]);
          continue;
        }
        LogProduct den;
        den.mant = pm[k];
        den.exp2 = exp2_[base + k];
        if (lse_[base + k] != 0) {
          best = std::max(best, log_num_[j] - den.log() - extra_[base + k]);
          continue;
        }
        den.canonical();
        if (have_slow_[j] == 0 || den.less(slow_min_[j])) {
          slow_min_[j] = den;
          have_slow_[j] = 1;
        }
      }
    }
    for (std::size_t j = 1; j < n; ++j) {
      LogProduct min_den;
      bool have = false;
      if (have_slow_[j] != 0) {
        min_den = slow_min_[j];
        have = true;
      }
      if (fast_min_[j] < std::numeric_limits<double>::infinity()) {
        LogProduct den;
        den.mant = fast_min_[j];
        den.canonical();
        if (!have || den.less(min_den)) {
          min_den = den;
          have = true;
        }
      }
      if (have) best = std::max(best, log_num_[j] - min_den.log());
    }
    return best;
  }

  std::size_t n_;
  KernelRing kr_;
  // Live pairs: row slot (i mod N) holds the pairs (i, j > i) at column j - i - 1. `slow` marks a
  // renormalised product or one with log-sum-exp terms (a before-mean that underflowed), which is
  // compared in canonical form; a row without slow pairs is scanned as plain doubles.
  std::vector<double> mant_, extra_;
  std::vector<long> exp2_;
  std::vector<std::uint8_t> slow_, lse_;
  std::vector<std::size_t> row_slow_;
  std::vector<double> inv_, c_, bf_, after_, at_, num_m_, num_x_, log_num_, fast_min_;
  std::vector<long> num_e_;
  std::vector<LogProduct> slow_min_;
  std::vector<std::uint8_t> have_slow_;
  // Row sums R(p) = sum_{k = p .. e} w(p, k) of the live rows, carried across buffers (each new
  // sample adds its column, in the ascending k order of a direct sum): the numerator's after-sum of
  // the split j itself, O(N) per buffer instead of a serial O(N) sum per j.
  std::vector<double> rsum_;
};

}  // namespace

std::vector<double> mbcd_published(const std::vector<double>& x, std::size_t n_req, double lambda) {
  const std::size_t len = x.size();
  if (len == 0) return {};
  check_mbcd(n_req, lambda);
  const std::size_t n = effective_window(n_req, len);
  const std::size_t m = len - n + 1;
  std::vector<double> v(m);
  MbcdPublished state(x, n, lambda);
  for (std::size_t s = 0; s < m; ++s) v[s] = state.next(s);
  return v;
}

// The suffix sums of log(mu_m / nu_m(i)) are taken as running products of the ratios, so a buffer
// costs O(N^2) multiplications and a log per i (and per change of scale) instead of a log per
// pair: max log P = log max P. The product is kept as mant * 2^e2 * exp(extra): factors or
// products leaving [1e-150, 1e150] are renormalised, and a pair whose mean underflowed (below
// kLseBelow) adds its log-sum-exp term to `extra`; before each change of scale the running maximum
// is flushed as a log.
std::vector<double> mbcd_olivares2015(const std::vector<double>& x, std::size_t n_req, double lambda) {
  const std::size_t len = x.size();
  if (len == 0) return {};
  check_mbcd(n_req, lambda);
  const std::size_t n = effective_window(n_req, len);
  const std::size_t m = len - n + 1;
  std::vector<double> v(m);
  KernelRing kr(x, n, lambda);
  // term[i*n + mm], i < mm: mu_mm / nu_mm(i), or log mu_mm - log nu_mm(i) where lse[i*n + mm]
  std::vector<double> term(n * n);
  std::vector<std::uint8_t> lse(n * n);
  for (std::size_t s = 0; s < m; ++s) {
    if (s == 0) kr.fill(0);
    else kr.add(s + n - 1, s);
    for (std::size_t mm = 1; mm < n; ++mm) {
      double after = 0.0;
      const double* wm = kr.row(s + mm, s);
      for (std::size_t k = mm; k < n; ++k) after += wm[k];
      const double mu = after / static_cast<double>(n - mm);
      double log_mu = std::numeric_limits<double>::quiet_NaN();  // only where a term needs it
      double before = 0.0;
      for (std::size_t i = mm; i-- > 0;) {
        before += wm[i];
        const double d = static_cast<double>(mm - i);
        const std::size_t idx = i * n + mm;
        if (mu >= kLseBelow && before >= kLseBelow * d) {
          term[idx] = mu * d / before;
          lse[idx] = 0;
          continue;
        }
        if (std::isnan(log_mu)) log_mu = mu >= kLseBelow ? std::log(mu) : log_mean_lse(kr, s + mm, s + mm, s + n - 1);
        const double nu = before / d;
        term[idx] = log_mu - (nu >= kLseBelow ? std::log(nu) : log_mean_lse(kr, s + mm, s + i, s + mm - 1));
        lse[idx] = 1;
      }
    }
    double best = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      double mant = 1.0, extra = 0.0, run = 0.0;  // run: max of mant since the last change of scale
      long e2 = 0;
      const auto flush = [&] {
        if (run > 0.0) best = std::max(best, std::log(run) + static_cast<double>(e2) * std::numbers::ln2 + extra);
        run = 0.0;
      };
      for (std::size_t mm = n; mm-- > i + 1;) {
        const std::size_t idx = i * n + mm;
        if (lse[idx] != 0) {
          flush();
          extra += term[idx];
        } else {
          double f = term[idx];
          if (f < 1e-150 || f > 1e150) {
            flush();
            int fe = 0;
            f = std::frexp(f, &fe);
            e2 += fe;
          }
          mant *= f;
          if (mant < 1e-150 || mant > 1e150) {
            flush();
            int me = 0;
            mant = std::frexp(mant, &me);
            e2 += me;
          }
        }
        run = std::max(run, mant);
      }
      flush();
    }
    v[s] = best;
  }
  return v;
}

std::vector<double> map_buffers(const std::vector<double>& v, std::size_t n_req, std::size_t len, BufferMap mode, double fill,
                                bool tail_last) {
  std::vector<double> out(len, fill);
  if (len == 0) return out;
  const std::size_t n = effective_window(n_req, len);
  const std::size_t last = len - n;
  switch (mode) {
    case BufferMap::centre:
      for (std::size_t k = 0; k < len; ++k) out[k] = v[centre_start(k, n, len)];
      break;
    case BufferMap::end:
      for (std::size_t k = n - 1; k < len; ++k) out[k] = v[k - (n - 1)];
      break;
    case BufferMap::start:
      for (std::size_t k = 0; k <= last; ++k) out[k] = v[k];
      if (tail_last)
        for (std::size_t k = last + 1; k < len; ++k) out[k] = v[last];
      break;
  }
  return out;
}

}  // namespace imubench::detection
