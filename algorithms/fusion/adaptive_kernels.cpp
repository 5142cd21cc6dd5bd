#include "algorithms/fusion/adaptive_kernels.hpp"

#include <cmath>

namespace imubench {

AdaptiveKernel::AdaptiveKernel(const AdaptiveKernelParams& p)
    : p_(p),
      L_(p.L),
      inv_lambda_(1.0L / static_cast<long double>(p.lambda)),
      sl_hrls_(1.0 / std::sqrt(p.lambda)),
      sl_qrd_(std::sqrt(p.lambda)) {
  reset();
}

void AdaptiveKernel::reset() {
  w_.assign(L_, 0.0);
  w_[0] = 1.0;
  sigma2_ = 0.0;
  first_ = true;
  if (p_.kind == AdaptiveKind::lms || p_.kind == AdaptiveKind::nlms || p_.kind == AdaptiveKind::mnlms) return;
  // Orthonormal DCT-II, C_ij = c_i cos(π (j + ½) i / L); w'(0) = C e₁ = the first column of C.
  dct_.assign(L_ * L_, 0.0);
  const long double pi_l = 3.141592653589793238462643383279502884L, Ll = static_cast<long double>(L_);
  for (std::size_t i = 0; i < L_; ++i)
    for (std::size_t j = 0; j < L_; ++j)
      dct_[i * L_ + j] = static_cast<double>(std::sqrt((i == 0 ? 1.0L : 2.0L) / Ll) *
                                             std::cos(pi_l * (static_cast<long double>(j) + 0.5L) * static_cast<long double>(i) / Ll));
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

double AdaptiveKernel::step(const double* u, double d) {
  switch (p_.kind) {
    case AdaptiveKind::lms:
    case AdaptiveKind::nlms:
    case AdaptiveKind::mnlms: return step_lms(u, d);
    default: break;
  }
  const std::size_t L = L_;
  if (L == 1) {
    if (p_.kind == AdaptiveKind::rls) return step_rls1(u[0], d);
    if (p_.kind == AdaptiveKind::hrls) return step_hrls1(u[0], d);
    return step_qrdrls1(u[0], d);
  } else {
    for (std::size_t i = 0; i < L; ++i) {  // v = C u
      double s = 0.0;
      for (std::size_t j = 0; j < L; ++j) s += dct_[i * L + j] * u[j];
      v_[i] = s;
    }
  }
  if (p_.kind == AdaptiveKind::rls) return step_rls(v_.data(), d);
  if (p_.kind == AdaptiveKind::hrls) return step_hrls(v_.data(), d);
  return step_qrdrls(v_.data(), d);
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

double AdaptiveKernel::step_rls(const double* v, double d) {
  using LD = long double;
  const std::size_t L = L_;
  LD* pi = pi_.data();  // π = P v
  LD y = 0.0L, vpv = 0.0L;
  for (std::size_t i = 0; i < L; ++i) {
    LD s = 0.0L;
    for (std::size_t j = 0; j < L; ++j) s += pl_[i * L + j] * v[j];
    pi[i] = s;
    vpv += v[i] * s;
    y += wl_[i] * v[i];
  }
  const LD e = static_cast<LD>(d) - y;
  const LD inv = 1.0L / (static_cast<LD>(p_.lambda) + vpv);
  const LD il = inv_lambda_;
  for (std::size_t i = 0; i < L; ++i) wl_[i] += pi[i] * inv * e;
  // P ← (P − k πᵀ)/λ with k = π/(λ + vᵀπ); computed on the upper triangle and mirrored (symmetric).
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = i; j < L; ++j) {
      const LD x = (pl_[i * L + j] - pi[i] * pi[j] * inv) * il;
      pl_[i * L + j] = x;
      pl_[j * L + i] = x;
    }
  return static_cast<double>(y);
}

double AdaptiveKernel::step_hrls(const double* v, double d) {
  const std::size_t L = L_, n = L + 1;
  const double sl = sl_hrls_;
  double y = 0.0;
  for (std::size_t i = 0; i < L; ++i) y += w_[i] * v[i];
  const double e = d - y;
  // Pre-array A = [[1, λ^{-1/2} vᵀS], [0, λ^{-1/2} S]], row-major n×n in work_.
  double* A = work_.data();
  A[0] = 1.0;
  for (std::size_t j = 0; j < L; ++j) A[1 + j] = 0.0;
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = 0; j < L; ++j) A[1 + j] += v[i] * M_[i * L + j];
  for (std::size_t j = 0; j < L; ++j) A[1 + j] *= sl;
  for (std::size_t i = 0; i < L; ++i) {
    A[(i + 1) * n] = 0.0;
    for (std::size_t j = 0; j < L; ++j) A[(i + 1) * n + 1 + j] = sl * M_[i * L + j];
  }
  // Householder reflection H = I − 2hhᵀ/hᵀh mapping the first row r onto |r| e₁ (A ← A H); only
  // rows 1..L are needed (row 0 becomes [|r|, 0ᵀ] by construction).
  double a2 = 0.0;
  for (std::size_t j = 1; j < n; ++j) a2 += A[j] * A[j];
  const double rn = std::sqrt(1.0 + a2);
  if (a2 > 0.0) {
    const double h0 = -a2 / (1.0 + rn);  // = 1 − |r| without cancellation
    const double f = 2.0 / (h0 * h0 + a2);
    for (std::size_t i = 1; i < n; ++i) {
      double* Ai = A + i * n;
      double t = Ai[0] * h0;
      for (std::size_t j = 1; j < n; ++j) t += Ai[j] * A[j];
      t *= f;
      Ai[0] -= t * h0;
      for (std::size_t j = 1; j < n; ++j) Ai[j] -= t * A[j];
    }
  }
  // Post-array [[γ^{-1/2}, 0], [g, S_new]]: gain k = g / γ^{-1/2}.
  for (std::size_t i = 0; i < L; ++i) {
    w_[i] += A[(i + 1) * n] / rn * e;
    for (std::size_t j = 0; j < L; ++j) M_[i * L + j] = A[(i + 1) * n + 1 + j];
  }
  return y;
}

double AdaptiveKernel::step_qrdrls(const double* v, double d) {
  const std::size_t L = L_;
  double y = 0.0;
  for (std::size_t i = 0; i < L; ++i) y += w_[i] * v[i];
  const double sl = sl_qrd_;
  double* x = work_.data();  // the appended row [vᵀ, d]
  for (std::size_t j = 0; j < L; ++j) x[j] = v[j];
  double xd = d;
  for (std::size_t i = 0; i < L; ++i) {
    for (std::size_t j = i; j < L; ++j) M_[i * L + j] *= sl;
    p_vec_[i] *= sl;
  }
  for (std::size_t i = 0; i < L; ++i) {
    const double a = M_[i * L + i], b = x[i];
    if (b == 0.0) continue;
    const double r = std::sqrt(a * a + b * b);  // no over/underflow at these magnitudes; hypot is 5x slower
    const double c = a / r, s = b / r;
    for (std::size_t j = i; j < L; ++j) {
      const double rij = M_[i * L + j];
      M_[i * L + j] = c * rij + s * x[j];
      x[j] = -s * rij + c * x[j];
    }
    const double pi = p_vec_[i];
    p_vec_[i] = c * pi + s * xd;
    xd = -s * pi + c * xd;
  }
  for (std::size_t ii = L; ii-- > 0;) {  // back substitution R w' = p
    double s = p_vec_[ii];
    for (std::size_t j = ii + 1; j < L; ++j) s -= M_[ii * L + j] * w_[j];
    w_[ii] = s / M_[ii * L + ii];
  }
  return y;
}

double AdaptiveKernel::step_rls1(double v, double d) {
  using LD = long double;
  const LD s = 0.0L + pl_[0] * v;  // π
  const LD vpv = 0.0L + v * s, y = 0.0L + wl_[0] * v;
  const LD e = static_cast<LD>(d) - y;
  const LD inv = 1.0L / (static_cast<LD>(p_.lambda) + vpv);
  wl_[0] += s * inv * e;
  pl_[0] = (pl_[0] - s * s * inv) * inv_lambda_;
  return static_cast<double>(y);
}

double AdaptiveKernel::step_hrls1(double v, double d) {
  const double sl = sl_hrls_, m = M_[0];
  const double y = 0.0 + w_[0] * v;
  const double e = d - y;
  const double a1 = (0.0 + v * m) * sl;  // pre-array [[1, a1], [0, a3]]
  double a2v = 0.0, a3 = sl * m;
  const double a2 = a1 * a1;
  const double rn = std::sqrt(1.0 + a2);
  if (a2 > 0.0) {
    const double h0 = -a2 / (1.0 + rn);
    const double f = 2.0 / (h0 * h0 + a2);
    double t = a2v * h0;
    t += a3 * a1;
    t *= f;
    a2v -= t * h0;
    a3 -= t * a1;
  }
  w_[0] += a2v / rn * e;
  M_[0] = a3;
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
