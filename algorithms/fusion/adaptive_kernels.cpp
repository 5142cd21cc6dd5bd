#include "algorithms/fusion/adaptive_kernels.hpp"

#include <cmath>

namespace imubench {

AdaptiveKernel::AdaptiveKernel(const AdaptiveKernelParams& p) : p_(p), L_(p.L) { reset(); }

void AdaptiveKernel::reset() {
  w_.assign(L_, 0.0);
  w_[0] = 1.0;
  wl_.assign(L_, 0.0L);
  wl_[0] = 1.0L;
  M_.assign(L_ * L_, 0.0L);
  v_.assign(L_ + 1, 0.0L);
  work_.assign((L_ + 1) * (L_ + 1), 0.0L);
  p_vec_.assign(L_, 0.0L);
  long double diag = p_.p0;
  if (p_.kind == AdaptiveKind::hrls) diag = std::sqrt(static_cast<long double>(p_.p0));          // S = P^{1/2}
  if (p_.kind == AdaptiveKind::qrdrls) diag = 1.0L / std::sqrt(static_cast<long double>(p_.p0));  // R = P^{-1/2}
  for (std::size_t i = 0; i < L_; ++i) M_[i * L_ + i] = diag;
  if (p_.kind == AdaptiveKind::qrdrls)
    for (std::size_t i = 0; i < L_; ++i) p_vec_[i] = M_[i * L_ + i] * wl_[i];  // p = R w
  if (p_.kind == AdaptiveKind::rls) {
    pl_.assign(L_ * L_, 0.0L);
    pl_work_.assign(L_, 0.0L);
    uv_.assign(L_, 0.0L);
    for (std::size_t i = 0; i < L_; ++i) pl_[i * L_ + i] = static_cast<long double>(p_.p0);
    // Orthonormal DCT-II, C_ij = c_i cos(π (j + ½) i / L); w'(0) = C e₁ = first column of C.
    dct_.assign(L_ * L_, 0.0L);
    const long double pi_l = 3.141592653589793238462643383279502884L, Ll = static_cast<long double>(L_);
    for (std::size_t i = 0; i < L_; ++i)
      for (std::size_t j = 0; j < L_; ++j)
        dct_[i * L_ + j] = std::sqrt((i == 0 ? 1.0L : 2.0L) / Ll) *
                           std::cos(pi_l * (static_cast<long double>(j) + 0.5L) * static_cast<long double>(i) / Ll);
    for (std::size_t i = 0; i < L_; ++i) wl_[i] = dct_[i * L_];
  }
  sigma2_ = 0.0;
  first_ = true;
}

std::vector<double> AdaptiveKernel::weights() const {
  if (p_.kind == AdaptiveKind::lms || p_.kind == AdaptiveKind::nlms || p_.kind == AdaptiveKind::mnlms) return w_;
  std::vector<double> w(L_, 0.0);
  for (std::size_t j = 0; j < L_; ++j) {
    if (p_.kind != AdaptiveKind::rls) {
      w[j] = static_cast<double>(wl_[j]);
      continue;
    }
    long double s = 0.0L;  // w = Cᵀ w'
    for (std::size_t i = 0; i < L_; ++i) s += dct_[i * L_ + j] * wl_[i];
    w[j] = static_cast<double>(s);
  }
  return w;
}

double AdaptiveKernel::step(const double* u, double d) {
  switch (p_.kind) {
    case AdaptiveKind::lms:
    case AdaptiveKind::nlms:
    case AdaptiveKind::mnlms: return step_lms(u, d);
    case AdaptiveKind::rls: return step_rls(u, d);
    case AdaptiveKind::hrls: return step_hrls(u, d);
    case AdaptiveKind::qrdrls: return step_qrdrls(u, d);
  }
  return 0.0;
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

double AdaptiveKernel::step_rls(const double* u_in, double d) {
  using LD = long double;
  const std::size_t L = L_;
  const LD* u = uv_.data();
  if (L == 1) {
    uv_[0] = u_in[0];
  } else {
    for (std::size_t i = 0; i < L; ++i) {  // v = C u
      LD s = 0.0L;
      for (std::size_t j = 0; j < L; ++j) s += dct_[i * L + j] * u_in[j];
      uv_[i] = s;
    }
  }
  LD* pi = pl_work_.data();  // π = P v
  LD y = 0.0L, upu = 0.0L;
  for (std::size_t i = 0; i < L; ++i) {
    LD s = 0.0L;
    for (std::size_t j = 0; j < L; ++j) s += pl_[i * L + j] * u[j];
    pi[i] = s;
    upu += u[i] * s;
    y += wl_[i] * u[i];
  }
  const LD e = static_cast<LD>(d) - y;
  const LD inv = 1.0L / (static_cast<LD>(p_.lambda) + upu);
  const LD il = 1.0L / static_cast<LD>(p_.lambda);
  for (std::size_t i = 0; i < L; ++i) wl_[i] += pi[i] * inv * e;
  // P ← (P − k πᵀ)/λ with k = π/(λ + vᵀπ); computed on the upper triangle and mirrored (symmetric).
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = i; j < L; ++j) {
      const LD v = (pl_[i * L + j] - pi[i] * pi[j] * inv) * il;
      pl_[i * L + j] = v;
      pl_[j * L + i] = v;
    }
  return static_cast<double>(y);
}

double AdaptiveKernel::step_hrls(const double* u, double d) {
  const std::size_t L = L_, n = L + 1;
  const long double sl = 1.0 / std::sqrt(p_.lambda);
  long double y = 0.0L;
  for (std::size_t i = 0; i < L; ++i) y += wl_[i] * u[i];
  const long double e = d - y;
  // Pre-array A = [[1, λ^{-1/2} uᵀS], [0, λ^{-1/2} S]], row-major n×n in work_.
  long double* A = work_.data();
  A[0] = 1.0;
  for (std::size_t j = 0; j < L; ++j) {
    long double s = 0.0L;
    for (std::size_t i = 0; i < L; ++i) s += u[i] * M_[i * L + j];
    A[1 + j] = sl * s;
  }
  for (std::size_t i = 0; i < L; ++i) {
    A[(i + 1) * n] = 0.0;
    for (std::size_t j = 0; j < L; ++j) A[(i + 1) * n + 1 + j] = sl * M_[i * L + j];
  }
  // Householder reflection H = I − 2vvᵀ/vᵀv mapping the first row r onto |r| e₁ (A ← A H).
  long double a2 = 0.0L;
  for (std::size_t j = 1; j < n; ++j) a2 += A[j] * A[j];
  const long double rn = std::sqrt(1.0 + a2);
  if (a2 > 0.0) {
    v_[0] = -a2 / (1.0 + rn);  // = 1 − |r| without cancellation
    for (std::size_t j = 1; j < n; ++j) v_[j] = A[j];
    const long double vv = v_[0] * v_[0] + a2;
    for (std::size_t i = 0; i < n; ++i) {
      long double t = 0.0L;
      for (std::size_t j = 0; j < n; ++j) t += A[i * n + j] * v_[j];
      t *= 2.0 / vv;
      for (std::size_t j = 0; j < n; ++j) A[i * n + j] -= t * v_[j];
    }
  }
  // Post-array [[γ^{-1/2}, 0], [g, S_new]]: gain k = g / γ^{-1/2}.
  const long double g0 = A[0];
  for (std::size_t i = 0; i < L; ++i) {
    wl_[i] += A[(i + 1) * n] / g0 * e;
    for (std::size_t j = 0; j < L; ++j) M_[i * L + j] = A[(i + 1) * n + 1 + j];
  }
  return static_cast<double>(y);
}

double AdaptiveKernel::step_qrdrls(const double* u, double d) {
  const std::size_t L = L_;
  long double y = 0.0L;
  for (std::size_t i = 0; i < L; ++i) y += wl_[i] * u[i];
  const long double sl = std::sqrt(p_.lambda);
  long double* x = work_.data();  // the appended row [uᵀ, d]
  for (std::size_t j = 0; j < L; ++j) x[j] = u[j];
  long double xd = d;
  for (std::size_t i = 0; i < L; ++i) {
    for (std::size_t j = i; j < L; ++j) M_[i * L + j] *= sl;
    p_vec_[i] *= sl;
  }
  for (std::size_t i = 0; i < L; ++i) {
    const long double a = M_[i * L + i], b = x[i];
    if (b == 0.0) continue;
    const long double r = std::hypot(a, b);
    const long double c = a / r, s = b / r;
    for (std::size_t j = i; j < L; ++j) {
      const long double rij = M_[i * L + j];
      M_[i * L + j] = c * rij + s * x[j];
      x[j] = -s * rij + c * x[j];
    }
    const long double pi = p_vec_[i];
    p_vec_[i] = c * pi + s * xd;
    xd = -s * pi + c * xd;
  }
  for (std::size_t ii = L; ii-- > 0;) {  // back substitution R w = p
    long double s = p_vec_[ii];
    for (std::size_t j = ii + 1; j < L; ++j) s -= M_[ii * L + j] * wl_[j];
    wl_[ii] = s / M_[ii * L + ii];
  }
  return static_cast<double>(y);
}

}  // namespace imubench
