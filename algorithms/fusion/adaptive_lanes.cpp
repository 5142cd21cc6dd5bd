#include "algorithms/fusion/adaptive_lanes.hpp"

#include <cmath>
#include <stdexcept>

#include "algorithms/core/param_lanes.hpp"

namespace imubench {

namespace {

#define IMUBENCH_INLINE inline __attribute__((always_inline))
constexpr std::size_t W = kParamLanes;

// The lanes' state in struct-of-arrays form: entry i of lane l at [i * W + l], so that every loop
// over l is one vector operation.
struct Lanes {
  AdaptiveKind kind = AdaptiveKind::nlms;
  std::size_t L = 1;
  bool first = true;                               // mnlms: σ² starts from the first u₀²
  std::vector<double> mu, eps, rho, sl, sigma2;    // W each
  std::vector<double> w, M, p;                     // L, L × L (row-major) and L entries per lane
  const double* dct = nullptr;                     // C (rls family at L > 1), shared by the lanes
  std::vector<double> u, v, a, x;                  // regressor u and v = C u (shared); scratch per lane
};

// The a-priori output y = wᵀv of every lane (0.0 + w₀v₀ + ..., the order of step()).
IMUBENCH_INLINE void dot_lanes(const Lanes& s, const double* v, double* y) {
  for (std::size_t l = 0; l < W; ++l) y[l] = 0.0;
  for (std::size_t i = 0; i < s.L; ++i)
    for (std::size_t l = 0; l < W; ++l) y[l] += s.w[i * W + l] * v[i];
}

// AdaptiveKernel::step_lms.
template <AdaptiveKind K>
IMUBENCH_INLINE void lms_step(Lanes& s, const double* u, double d, double* y) {
  const std::size_t L = s.L;
  dot_lanes(s, u, y);
  double uu = 0.0;
  for (std::size_t i = 0; i < L; ++i) uu += u[i] * u[i];
  double g[W];
  for (std::size_t l = 0; l < W; ++l) g[l] = s.mu[l] * (d - y[l]);
  if constexpr (K == AdaptiveKind::nlms)
    for (std::size_t l = 0; l < W; ++l) g[l] /= s.eps[l] + uu;
  if constexpr (K == AdaptiveKind::mnlms) {
    const double u2 = u[0] * u[0];
    for (std::size_t l = 0; l < W; ++l) {
      s.sigma2[l] = s.first ? u2 : s.rho[l] * s.sigma2[l] + (1.0 - s.rho[l]) * u[0] * u[0];
      g[l] /= s.eps[l] + static_cast<double>(L) * s.sigma2[l];
    }
  }
  s.first = false;
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t l = 0; l < W; ++l) s.w[i * W + l] += g[l] * u[i];
}

// AdaptiveKernel::step_hrls1 (L = 1, closed form); the branch on a₁ ≠ 0 is a select per lane.
IMUBENCH_INLINE void hrls1_step(Lanes& s, double v, double d, double* y) {
  for (std::size_t l = 0; l < W; ++l) {
    const double yl = 0.0 + s.w[l] * v, e = d - yl;
    const double a3 = s.sl[l] * s.M[l], a1 = a3 * v;
    const double r2 = 1.0 + a1 * a1;
    const bool nz = a1 != 0.0;
    s.w[l] = nz ? s.w[l] + (a3 * a1) / r2 * e : s.w[l];
    s.M[l] = nz ? -a3 / std::sqrt(r2) : a3;
    y[l] = yl;
  }
}

// AdaptiveKernel::step_qrdrls1 (L = 1); v is shared, so its branch is one for all lanes.
IMUBENCH_INLINE void qrdrls1_step(Lanes& s, double v, double d, double* y) {
  for (std::size_t l = 0; l < W; ++l) {
    y[l] = 0.0 + s.w[l] * v;
    double r00 = s.M[l] * s.sl[l], p0 = s.p[l] * s.sl[l];
    if (v != 0.0) {
      const double r = std::sqrt(r00 * r00 + v * v);
      const double c = r00 / r, sn = v / r;
      r00 = c * r00 + sn * v;
      p0 = c * p0 + sn * d;
    }
    s.M[l] = r00, s.p[l] = p0;
    s.w[l] = p0 / r00;
  }
}

// AdaptiveKernel::step_hrls on v = C u (L > 1): the pre-array, the Householder reflection, the gain.
IMUBENCH_INLINE void hrls_step(Lanes& s, const double* v, double d, double* y) {
  const std::size_t L = s.L;
  double* S = s.M.data();
  double* a = s.a.data();
  double e[W], a2[W], rn[W], h0[W], f[W];
  dot_lanes(s, v, y);
  for (std::size_t l = 0; l < W; ++l) e[l] = d - y[l];
  for (std::size_t j = 0; j < L * W; ++j) a[j] = 0.0;
  for (std::size_t i = 0; i < L; ++i)
    for (std::size_t j = 0; j < L; ++j)
      for (std::size_t l = 0; l < W; ++l) a[j * W + l] += v[i] * S[(i * L + j) * W + l];
  for (std::size_t j = 0; j < L; ++j)
    for (std::size_t l = 0; l < W; ++l) a[j * W + l] *= s.sl[l];
  for (std::size_t k = 0; k < L * L; ++k)
    for (std::size_t l = 0; l < W; ++l) S[k * W + l] = s.sl[l] * S[k * W + l];
  for (std::size_t l = 0; l < W; ++l) a2[l] = 0.0;
  for (std::size_t j = 0; j < L; ++j)
    for (std::size_t l = 0; l < W; ++l) a2[l] += a[j * W + l] * a[j * W + l];
  for (std::size_t l = 0; l < W; ++l) {
    rn[l] = std::sqrt(1.0 + a2[l]);
    h0[l] = -a2[l] / (1.0 + rn[l]);
    f[l] = 2.0 / (h0[l] * h0[l] + a2[l]);
  }
  for (std::size_t i = 0; i < L; ++i) {
    double* Si = S + i * L * W;
    double t[W];
    for (std::size_t l = 0; l < W; ++l) t[l] = 0.0 * h0[l];
    for (std::size_t j = 0; j < L; ++j)
      for (std::size_t l = 0; l < W; ++l) t[l] += Si[j * W + l] * a[j * W + l];
    for (std::size_t l = 0; l < W; ++l) t[l] *= f[l];
    for (std::size_t j = 0; j < L; ++j)
      for (std::size_t l = 0; l < W; ++l) Si[j * W + l] = a2[l] > 0.0 ? Si[j * W + l] - t[l] * a[j * W + l] : Si[j * W + l];
    for (std::size_t l = 0; l < W; ++l) {
      const double g = a2[l] > 0.0 ? 0.0 - t[l] * h0[l] : 0.0;  // a = 0: step() adds 0.0 / rn * e
      s.w[i * W + l] += g / rn[l] * e[l];
    }
  }
}

// AdaptiveKernel::step_qrdrls on v = C u (L > 1): L Givens rotations (a zero one skipped per lane),
// then the back substitution.
IMUBENCH_INLINE void qrdrls_step(Lanes& s, const double* v, double d, double* y) {
  const std::size_t L = s.L;
  double* R = s.M.data();
  double* p = s.p.data();
  double* x = s.x.data();
  double xd[W];
  dot_lanes(s, v, y);
  for (std::size_t j = 0; j < L; ++j)
    for (std::size_t l = 0; l < W; ++l) x[j * W + l] = v[j];
  for (std::size_t l = 0; l < W; ++l) xd[l] = d;
  for (std::size_t i = 0; i < L; ++i) {
    for (std::size_t j = i; j < L; ++j)
      for (std::size_t l = 0; l < W; ++l) R[(i * L + j) * W + l] *= s.sl[l];
    for (std::size_t l = 0; l < W; ++l) p[i * W + l] *= s.sl[l];
  }
  for (std::size_t i = 0; i < L; ++i) {
    double c[W], sn[W];
    bool nz[W];
    for (std::size_t l = 0; l < W; ++l) {
      const double ai = R[(i * L + i) * W + l], b = x[i * W + l];
      nz[l] = b != 0.0;
      const double r = std::sqrt(ai * ai + b * b);
      c[l] = ai / r, sn[l] = b / r;
    }
    for (std::size_t j = i; j < L; ++j)
      for (std::size_t l = 0; l < W; ++l) {
        const double rij = R[(i * L + j) * W + l], xj = x[j * W + l];
        R[(i * L + j) * W + l] = nz[l] ? c[l] * rij + sn[l] * xj : rij;
        x[j * W + l] = nz[l] ? -sn[l] * rij + c[l] * xj : xj;
      }
    for (std::size_t l = 0; l < W; ++l) {
      const double pi = p[i * W + l];
      p[i * W + l] = nz[l] ? c[l] * pi + sn[l] * xd[l] : pi;
      xd[l] = nz[l] ? -sn[l] * pi + c[l] * xd[l] : xd[l];
    }
  }
  for (std::size_t ii = L; ii-- > 0;) {
    double t[W];
    for (std::size_t l = 0; l < W; ++l) t[l] = p[ii * W + l];
    for (std::size_t j = ii + 1; j < L; ++j)
      for (std::size_t l = 0; l < W; ++l) t[l] -= R[(ii * L + j) * W + l] * s.w[j * W + l];
    for (std::size_t l = 0; l < W; ++l) s.w[ii * W + l] = t[l] / R[(ii * L + ii) * W + l];
  }
}

// The whole record for kind K: shift x[k] into u (AdaptiveLimbFilter::step), v = C u for the rls
// family at L > 1 (as step_n computes it), one lane step.
template <AdaptiveKind K>
IMUBENCH_INLINE void run_body(Lanes& s, const double* x, const double* d, std::size_t n, double* y) {
  const std::size_t L = s.L;
  double* u = s.u.data();
  double* v = s.v.data();
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = L - 1; i > 0; --i) u[i] = u[i - 1];
    u[0] = x[k];
    double* yk = y + k * W;
    if constexpr (K == AdaptiveKind::lms || K == AdaptiveKind::nlms || K == AdaptiveKind::mnlms) {
      lms_step<K>(s, u, d[k], yk);
    } else if (L == 1) {
      if constexpr (K == AdaptiveKind::hrls) hrls1_step(s, u[0], d[k], yk);
      else qrdrls1_step(s, u[0], d[k], yk);
    } else {
      for (std::size_t i = 0; i < L; ++i) {
        double t = 0.0;
        for (std::size_t j = 0; j < L; ++j) t += s.dct[i * L + j] * u[j];
        v[i] = t;
      }
      if constexpr (K == AdaptiveKind::hrls) hrls_step(s, v, d[k], yk);
      else qrdrls_step(s, v, d[k], yk);
    }
  }
}

#define IMUBENCH_ADAPTIVE_LANES(NAME, TARGET)                                                          \
  TARGET void run_##NAME(Lanes& s, const double* x, const double* d, std::size_t n, double* y) {       \
    switch (s.kind) {                                                                                  \
      case AdaptiveKind::lms: return run_body<AdaptiveKind::lms>(s, x, d, n, y);                       \
      case AdaptiveKind::nlms: return run_body<AdaptiveKind::nlms>(s, x, d, n, y);                     \
      case AdaptiveKind::mnlms: return run_body<AdaptiveKind::mnlms>(s, x, d, n, y);                   \
      case AdaptiveKind::hrls: return run_body<AdaptiveKind::hrls>(s, x, d, n, y);                     \
      case AdaptiveKind::qrdrls: return run_body<AdaptiveKind::qrdrls>(s, x, d, n, y);                 \
      case AdaptiveKind::rls: break;                                                                   \
    }                                                                                                  \
    throw std::logic_error("run_adaptive_lanes: rls has no lane kernel");                              \
  }

IMUBENCH_ADAPTIVE_LANES(baseline, )
#if defined(IMUBENCH_HAS_X86_LEVELS)
IMUBENCH_ADAPTIVE_LANES(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
IMUBENCH_ADAPTIVE_LANES(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#endif

// Lane l from kernels[l] (past the last kernel: a copy of the first, whose results are dropped).
Lanes seed_lanes(const std::vector<const AdaptiveKernel*>& kernels) {
  const AdaptiveKernel::LaneSeed first = kernels.front()->lane_seed();
  Lanes s;
  s.kind = first.p.kind;
  s.L = first.L;
  s.first = first.first;
  const std::size_t L = s.L;
  const bool square = s.kind == AdaptiveKind::hrls || s.kind == AdaptiveKind::qrdrls;
  s.mu.resize(W), s.eps.resize(W), s.rho.resize(W), s.sl.resize(W), s.sigma2.resize(W);
  s.w.resize(L * W), s.p.resize(L * W), s.M.resize(square ? L * L * W : 0);
  s.u.assign(L, 0.0), s.v.assign(L, 0.0), s.a.assign(L * W, 0.0), s.x.assign(L * W, 0.0);
  if (square && L > 1) s.dct = first.dct.data();
  for (std::size_t l = 0; l < W; ++l) {
    const AdaptiveKernel::LaneSeed k = (l < kernels.size() ? kernels[l] : kernels.front())->lane_seed();
    if (k.p.kind != s.kind || k.L != L || k.first != s.first || k.w.size() != L)
      throw std::logic_error("run_adaptive_lanes: the kernels differ in kind or length, or one was not reset");
    s.mu[l] = k.p.mu, s.eps[l] = k.p.eps, s.rho[l] = k.p.rho, s.sl[l] = k.sl, s.sigma2[l] = k.sigma2;
    for (std::size_t i = 0; i < L; ++i) s.w[i * W + l] = k.w[i];
    if (!square) continue;
    for (std::size_t i = 0; i < L * L; ++i) s.M[i * W + l] = k.M[i];
    for (std::size_t i = 0; i < L; ++i) s.p[i * W + l] = k.p_vec[i];
  }
  return s;
}

}  // namespace

bool adaptive_kind_has_lanes(AdaptiveKind kind) { return kind != AdaptiveKind::rls; }

void run_adaptive_lanes(const std::vector<const AdaptiveKernel*>& kernels, const double* x, const double* d, std::size_t n,
                        double* y, IsaLevel level) {
  if (kernels.empty() || kernels.size() > W) throw std::invalid_argument("run_adaptive_lanes: 1 to kParamLanes kernels");
  Lanes s = seed_lanes(kernels);
#if defined(IMUBENCH_HAS_X86_LEVELS)
  if (level == IsaLevel::x86_64_v4 && cpu_runs(level)) return run_x86_64_v4(s, x, d, n, y);
  if (level == IsaLevel::x86_64_v3 && cpu_runs(level)) return run_x86_64_v3(s, x, d, n, y);
#endif
  (void)level;
  run_baseline(s, x, d, n, y);
}

}  // namespace imubench
