#include "algorithms/fusion/adaptive_kernels.hpp"

#include <cassert>

#include <cmath>
#include <vector>

namespace imubench {

namespace {
// Orthonormal DCT-II, C_ij = c_i cos(π (j + ½) i / L), row-major, computed in extended precision.
std::vector<double> make_dct2(std::size_t L) {
  std::vector<double> c(L * L, 0.0);
  const long double pi_l = 3.141592653589793238462643383279502884L, Ll = static_cast<long double>(L);
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = 0; j < L; ++j)
      c[i * L + j] = static_cast<double>(std::sqrt((i == 0 ? 1.0L : 2.0L) / Ll) *
                                         std::cos(pi_l * (static_cast<long double>(j) + 0.5L) * static_cast<long double>(i) / Ll));
  return c;
}

// The matrices of the grids' lengths once per process (the long-double cosines cost more than a
// short tuner evaluation); other lengths are computed per kernel.
std::vector<double> dct2_matrix(std::size_t L) {
  constexpr std::size_t kCached = 16;
  static const std::vector<std::vector<double>> table = [] {
    std::vector<std::vector<double>> t(kCached + 1);
    for (std::size_t n = 1; n <= kCached; ++n) t[n] = make_dct2(n);
    return t;
  }();
  return L <= kCached ? table[L] : make_dct2(L);
}
}  // namespace

AdaptiveKernel::AdaptiveKernel(const AdaptiveKernelParams& p)
    : p_(p),
      L_(p.L),
      inv_lambda_(1.0L / static_cast<long double>(p.lambda)),
      sl_hrls_(1.0 / std::sqrt(p.lambda)),
      sl_qrd_(std::sqrt(p.lambda)) {
  // No reset() here: the state (the L x L DCT and P/S/R) is built by reset(), which every run
  // calls first; construction stays cheap for config validation (L up to 600 in orient_full).
  if (p_.kind == AdaptiveKind::rls || p_.kind == AdaptiveKind::hrls || p_.kind == AdaptiveKind::qrdrls)
    step_n_ = select_step(p_.generic ? 0 : L_, p_.kind);
}

AdaptiveKernel::StepFn AdaptiveKernel::select_step(std::size_t n, AdaptiveKind kind) {
  static_assert(kMaxFixedL == 12, "list every fixed length below");
  switch (n) {
    case 2: return pick_step<2>(kind);
    case 3: return pick_step<3>(kind);
    case 4: return pick_step<4>(kind);
    case 5: return pick_step<5>(kind);
    case 6: return pick_step<6>(kind);
    case 7: return pick_step<7>(kind);
    case 8: return pick_step<8>(kind);
    case 9: return pick_step<9>(kind);
    case 10: return pick_step<10>(kind);
    case 11: return pick_step<11>(kind);
    case 12: return pick_step<12>(kind);
    default: return pick_step<0>(kind);
  }
}

void AdaptiveKernel::reset() {
  w_.assign(L_, 0.0);
  w_[0] = 1.0;
  sigma2_ = 0.0;
  first_ = true;
  if (p_.kind == AdaptiveKind::lms || p_.kind == AdaptiveKind::nlms || p_.kind == AdaptiveKind::mnlms) return;
  dct_ = dct2_matrix(L_);
  for (std::size_t i = 0; i < L_; ++i) w_[i] = dct_[i * L_];
  v_.assign(L_, 0.0);
  if (p_.kind == AdaptiveKind::rls) {
    wl_.assign(w_.begin(), w_.end());
    pl_.assign(L_ * L_, 0.0L);
    pi_.assign(L_, 0.0L);
    for (std::size_t i = 0; i < L_; ++i) pl_[i * L_ + i] = static_cast<long double>(p_.p0);
    return;
  }
  M_.assign(L_ * L_, 0.0);
  work_.assign((L_ + 1) * (L_ + 1), 0.0);
  p_vec_.assign(L_, 0.0);
  const double diag = p_.kind == AdaptiveKind::hrls ? std::sqrt(p_.p0)         // S = P^{1/2}
                                                    : 1.0 / std::sqrt(p_.p0);  // R = P^{-1/2}
  for (std::size_t i = 0; i < L_; ++i) M_[i * L_ + i] = diag;
  if (p_.kind == AdaptiveKind::qrdrls)
    for (std::size_t i = 0; i < L_; ++i) p_vec_[i] = diag * w_[i];  // p = R w'
}

std::vector<double> AdaptiveKernel::weights() const {
  if (w_.empty()) {  // before the first reset(): the pass-through start e₁
    std::vector<double> e1(L_, 0.0);
    if (L_ > 0) e1[0] = 1.0;
    return e1;
  }
  if (p_.kind == AdaptiveKind::lms || p_.kind == AdaptiveKind::nlms || p_.kind == AdaptiveKind::mnlms) return w_;
  std::vector<double> w(L_, 0.0);
  for (std::size_t j = 0; j < L_; ++j) {  // w = Cᵀ w'
    long double s = 0.0L;
    for (std::size_t i = 0; i < L_; ++i)
      s += dct_[i * L_ + j] * (p_.kind == AdaptiveKind::rls ? wl_[i] : static_cast<long double>(w_[i]));
    w[j] = static_cast<double>(s);
  }
  return w;
}

namespace {
// Scratch of a kernel instance: on the stack for a fixed length N, the heap vector for N = 0.
template <class T, std::size_t N>
struct Scratch {
  T buf[N];
  T* get(std::vector<T>&) { return buf; }
};
template <class T>
struct Scratch<T, 0> {
  T* get(std::vector<T>& v) { return v.data(); }
};
}  // namespace

template <std::size_t N>
AdaptiveKernel::StepFn AdaptiveKernel::pick_step(AdaptiveKind kind) {
  if (kind == AdaptiveKind::rls) return &AdaptiveKernel::step_n<AdaptiveKind::rls, N>;
  if (kind == AdaptiveKind::hrls) return &AdaptiveKernel::step_n<AdaptiveKind::hrls, N>;
  return &AdaptiveKernel::step_n<AdaptiveKind::qrdrls, N>;
}

double AdaptiveKernel::step(const double* u, double d) {
  assert(!w_.empty() && "AdaptiveKernel: reset() before the first step");
  switch (p_.kind) {
    case AdaptiveKind::lms:
    case AdaptiveKind::nlms:
    case AdaptiveKind::mnlms: return step_lms(u, d);
    default: break;
  }
  if (L_ == 1) {
    if (p_.kind == AdaptiveKind::rls) return step_rls1(u[0], d);
    if (p_.kind == AdaptiveKind::hrls) return step_hrls1(u[0], d);
    return step_qrdrls1(u[0], d);
  }
  return (this->*step_n_)(u, d);
}

template <AdaptiveKind K, std::size_t N>
double AdaptiveKernel::step_n(const double* u, double d) {
  const std::size_t L = N ? N : L_;
  Scratch<double, N> vs;
  double* v = vs.get(v_);
  for (std::size_t i = 0; i < L; ++i) {  // v = C u
    double s = 0.0;
    for (std::size_t j = 0; j < L; ++j) s += dct_[i * L + j] * u[j];
    v[i] = s;
  }
  if constexpr (K == AdaptiveKind::rls) return step_rls<N>(v, d);
  else if constexpr (K == AdaptiveKind::hrls) return step_hrls<N>(v, d);
  else return step_qrdrls<N>(v, d);
}

double AdaptiveKernel::step_lms(const double* u, double d) {
  double y = 0.0, uu = 0.0;
  for (std::size_t i = 0; i < L_; ++i) y += w_[i] * u[i], uu += u[i] * u[i];
  const double e = d - y;
  double g = p_.mu * e;
  if (p_.kind == AdaptiveKind::nlms) g /= p_.eps + uu;
  if (p_.kind == AdaptiveKind::mnlms) {
    sigma2_ = first_ ? u[0] * u[0] : p_.rho * sigma2_ + (1.0 - p_.rho) * u[0] * u[0];
    g /= p_.eps + static_cast<double>(L_) * sigma2_;
  }
  first_ = false;
  for (std::size_t i = 0; i < L_; ++i) w_[i] += g * u[i];
  return y;
}

template <std::size_t N>
double AdaptiveKernel::step_rls(const double* v, double d) {
  using LD = long double;
  const std::size_t L = N ? N : L_;
  LD* P = pl_.data();  // only the upper triangle j >= i is kept: P is symmetric
  LD* w = wl_.data();
  Scratch<LD, N> ps;
  LD* pi = ps.get(pi_);  // π = P v
  LD y = 0.0L, vpv = 0.0L;
  for (std::size_t i = 0; i < L; ++i) {
    LD s = 0.0L;
    for (std::size_t j = 0; j < L; ++j) s += (j >= i ? P[i * L + j] : P[j * L + i]) * v[j];
    pi[i] = s;
    vpv += v[i] * s;
    y += w[i] * v[i];
  }
  const LD e = static_cast<LD>(d) - y;
  const LD inv = 1.0L / (static_cast<LD>(p_.lambda) + vpv);
  const LD il = inv_lambda_;
  for (std::size_t i = 0; i < L; ++i) w[i] += pi[i] * inv * e;
  // P ← (P − k πᵀ)/λ with k = π/(λ + vᵀπ), on the upper triangle.
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = i; j < L; ++j) P[i * L + j] = (P[i * L + j] - pi[i] * pi[j] * inv) * il;
  return static_cast<double>(y);
}

template <std::size_t N>
double AdaptiveKernel::step_hrls(const double* v, double d) {
  const std::size_t L = N ? N : L_;
  const double sl = sl_hrls_;
  double* S = M_.data();
  double* w = w_.data();
  double y = 0.0;
  for (std::size_t i = 0; i < L; ++i) y += w[i] * v[i];
  const double e = d - y;
  // Pre-array A = [[1, aᵀ], [0, λ^{-1/2} S]] with a = λ^{-1/2} Sᵀv, kept in place: a in scratch,
  // the lower block in S itself, the zero column implicit.
  Scratch<double, N> as;
  double* a = as.get(work_);
  for (std::size_t j = 0; j < L; ++j) a[j] = 0.0;
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = 0; j < L; ++j) a[j] += v[i] * S[i * L + j];
  for (std::size_t j = 0; j < L; ++j) a[j] *= sl;
  for (std::size_t k = 0; k < L * L; ++k) S[k] = sl * S[k];
  // Householder reflection H = I − 2hhᵀ/hᵀh mapping the first row r = [1, aᵀ] onto |r| e₁ (A ← A H);
  // rows 1..L only (row 0 becomes [|r|, 0ᵀ] by construction). Post-array [[γ^{-1/2}, 0], [g, S_new]].
  double a2 = 0.0;
  for (std::size_t j = 0; j < L; ++j) a2 += a[j] * a[j];
  const double rn = std::sqrt(1.0 + a2);
  if (a2 > 0.0) {
    const double h0 = -a2 / (1.0 + rn);  // = 1 − |r| without cancellation
    const double f = 2.0 / (h0 * h0 + a2);
    for (std::size_t i = 0; i < L; ++i) {
      double* Si = S + i * L;
      double t = 0.0 * h0;  // the implicit zero of column 0, as the full pre-array had it
      for (std::size_t j = 0; j < L; ++j) t += Si[j] * a[j];
      t *= f;
      const double g = 0.0 - t * h0;
      for (std::size_t j = 0; j < L; ++j) Si[j] -= t * a[j];
      w[i] += g / rn * e;  // gain k = g / γ^{-1/2}
    }
  } else {
    for (std::size_t i = 0; i < L; ++i) w[i] += 0.0 / rn * e;
  }
  return y;
}

template <std::size_t N>
double AdaptiveKernel::step_qrdrls(const double* v, double d) {
  const std::size_t L = N ? N : L_;
  double* R = M_.data();
  double* p = p_vec_.data();
  double* w = w_.data();
  double y = 0.0;
  for (std::size_t i = 0; i < L; ++i) y += w[i] * v[i];
  const double sl = sl_qrd_;
  Scratch<double, N> xs;
  double* x = xs.get(work_);  // the appended row [vᵀ, d]
  for (std::size_t j = 0; j < L; ++j) x[j] = v[j];
  double xd = d;
  for (std::size_t i = 0; i < L; ++i) {
    for (std::size_t j = i; j < L; ++j) R[i * L + j] *= sl;
    p[i] *= sl;
  }
  for (std::size_t i = 0; i < L; ++i) {
    const double a = R[i * L + i], b = x[i];
    if (b == 0.0) continue;
    const double r = std::sqrt(a * a + b * b);  // no over/underflow at these magnitudes; hypot is 5x slower
    const double c = a / r, s = b / r;
    for (std::size_t j = i; j < L; ++j) {
      const double rij = R[i * L + j];
      R[i * L + j] = c * rij + s * x[j];
      x[j] = -s * rij + c * x[j];
    }
    const double pi = p[i];
    p[i] = c * pi + s * xd;
    xd = -s * pi + c * xd;
  }
  for (std::size_t ii = L; ii-- > 0;) {  // back substitution R w' = p
    double s = p[ii];
    for (std::size_t j = ii + 1; j < L; ++j) s -= R[ii * L + j] * w[j];
    w[ii] = s / R[ii * L + ii];
  }
  return y;
}

double AdaptiveKernel::step_rls1(double v, double d) {
  using LD = long double;
  // At L = 1 the update P ← λ⁻¹ (P − π (λ + v π)⁻¹ π), π = P v, is P / (λ + v π) exactly: no
  // cancellation, and one multiplication instead of three after the division.
  const LD p = pl_[0], s = p * v;  // π
  const LD y = 0.0L + wl_[0] * v;
  const LD e = static_cast<LD>(d) - y;
  const LD inv = 1.0L / (static_cast<LD>(p_.lambda) + (0.0L + v * s));
  wl_[0] += s * inv * e;
  pl_[0] = p * inv;
  return static_cast<double>(y);
}

double AdaptiveKernel::step_hrls1(double v, double d) {
  // step_hrls at L = 1 in closed form. The reflection of the pre-array [[1, a1], [0, a3]]
  // (a3 = λ^{-1/2} S, a1 = a3 v) has h0 = 1 − r and f = 1 / (r (r − 1)) with r = √(1 + a1²), so it
  // maps a3 to −a3 / r and gives the gain (a3 a1 / r) / r: the same algebra, with one square root
  // and one division on the chain instead of a root and three divisions in sequence.
  const double y = 0.0 + w_[0] * v, e = d - y;
  const double a3 = sl_hrls_ * M_[0], a1 = a3 * v;
  if (a1 != 0.0) {
    const double r2 = 1.0 + a1 * a1;
    w_[0] += (a3 * a1) / r2 * e;
    M_[0] = -a3 / std::sqrt(r2);
  } else {
    M_[0] = a3;
  }
  return y;
}

double AdaptiveKernel::step_qrdrls1(double v, double d) {
  const double y = 0.0 + w_[0] * v;
  const double sl = sl_qrd_;
  double r00 = M_[0] * sl, p0 = p_vec_[0] * sl;
  if (v != 0.0) {
    const double r = std::sqrt(r00 * r00 + v * v);
    const double c = r00 / r, s = v / r;
    r00 = c * r00 + s * v;
    p0 = c * p0 + s * d;
  }
  M_[0] = r00, p_vec_[0] = p0;
  w_[0] = p0 / r00;
  return y;
}

}  // namespace imubench
