#include "algorithms/fusion/adaptive_lanes.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "algorithms/core/lane_vector.hpp"

namespace imubench {

namespace {

using lanes::splat;
using lanes::sqrt_lanes;
using lanes::V;
constexpr std::size_t W = lanes::W;

// The lanes' state: entry i of every lane in one V, the V's in one array.
struct Lanes {
  Lanes(AdaptiveKind k, std::size_t n) : kind(k), L(n), buf(5 + 5 * n + n * n, lanes::LaneSlot{}), u(n, 0.0), v(n, 0.0) {
    V* b = reinterpret_cast<V*>(buf.data());
    mu = b, eps = b + 1, rho = b + 2, sl = b + 3, sigma2 = b + 4;
    w = b + 5, p = w + n, a = p + n, x = a + n, M = x + n;
  }
  Lanes(const Lanes&) = delete;
  Lanes& operator=(const Lanes&) = delete;
  AdaptiveKind kind;
  std::size_t L;
  bool first = true;  // mnlms: σ² starts from the first u₀²
  std::vector<lanes::LaneSlot> buf;
  V *mu, *eps, *rho, *sl, *sigma2;  // one each
  V *w, *p, *a, *x, *M;             // L each (a, x: scratch of hrls, qrdrls), M: L × L (row-major)
  const double* dct = nullptr;      // C (rls family at L > 1), shared by the lanes
  std::vector<double> u, v;         // regressor u and v = C u, shared
};

// The a-priori output y = wᵀv of every lane (0.0 + w₀v₀ + ..., the order of step()).
IMUBENCH_LANE_INLINE V dot_lanes(const Lanes& s, const double* v) {
  V y = splat(0.0);
  for (std::size_t i = 0; i < s.L; ++i) y += s.w[i] * v[i];
  return y;
}

// AdaptiveKernel::step_lms.
template <AdaptiveKind K>
IMUBENCH_LANE_INLINE V lms_step(Lanes& s, const double* u, double d) {
  const std::size_t L = s.L;
  const V y = dot_lanes(s, u);
  double uu = 0.0;
  for (std::size_t i = 0; i < L; ++i) uu += u[i] * u[i];
  V g = (*s.mu) * (d - y);
  if constexpr (K == AdaptiveKind::nlms) g /= (*s.eps) + uu;
  if constexpr (K == AdaptiveKind::mnlms) {
    (*s.sigma2) = s.first ? splat(u[0] * u[0]) : (*s.rho) * (*s.sigma2) + (1.0 - (*s.rho)) * u[0] * u[0];
    g /= (*s.eps) + static_cast<double>(L) * (*s.sigma2);
  }
  s.first = false;
  for (std::size_t i = 0; i < L; ++i) s.w[i] += g * u[i];
  return y;
}

// AdaptiveKernel::step_hrls1 (L = 1, closed form); the branch on a₁ ≠ 0 is a select per lane.
IMUBENCH_LANE_INLINE V hrls1_step(Lanes& s, double v, double d) {
  const V y = 0.0 + s.w[0] * v, e = d - y;
  const V a3 = (*s.sl) * s.M[0], a1 = a3 * v;
  const V r2 = 1.0 + a1 * a1;
  const auto nz = a1 != splat(0.0);
  s.w[0] = nz ? s.w[0] + (a3 * a1) / r2 * e : s.w[0];
  s.M[0] = nz ? -a3 / sqrt_lanes(r2) : a3;
  return y;
}

// AdaptiveKernel::step_qrdrls1 (L = 1); v is shared, so its branch is one for all lanes.
IMUBENCH_LANE_INLINE V qrdrls1_step(Lanes& s, double v, double d) {
  const V y = 0.0 + s.w[0] * v;
  V r00 = s.M[0] * (*s.sl), p0 = s.p[0] * (*s.sl);
  if (v != 0.0) {
    const V r = sqrt_lanes(r00 * r00 + v * v);
    const V c = r00 / r, sn = v / r;
    r00 = c * r00 + sn * v;
    p0 = c * p0 + sn * d;
  }
  s.M[0] = r00, s.p[0] = p0;
  s.w[0] = p0 / r00;
  return y;
}

// AdaptiveKernel::step_hrls on v = C u (L > 1): the pre-array, the Householder reflection, the gain.
// Each a_j and t_i sums its terms in step()'s order, in a register; the scaling of S by λ^{-1/2}
// happens row by row just before the row is reflected (it reads nothing else).
IMUBENCH_LANE_INLINE V hrls_step(Lanes& s, const double* v, double d) {
  const std::size_t L = s.L;
  V* S = s.M;
  V* a = s.a;
  const V sl = *s.sl;
  const V y = dot_lanes(s, v), e = d - y;
  V a2 = splat(0.0);
  for (std::size_t j = 0; j < L; ++j) {
    V t = splat(0.0);
    for (std::size_t i = 0; i < L; ++i) t += v[i] * S[i * L + j];
    a[j] = t * sl;
    a2 += a[j] * a[j];
  }
  const V rn = sqrt_lanes(1.0 + a2);
  const V h0 = -a2 / (1.0 + rn);
  const V f = 2.0 / (h0 * h0 + a2);
  const auto pos = a2 > splat(0.0);
  for (std::size_t i = 0; i < L; ++i) {
    V* Si = S + i * L;
    V t = 0.0 * h0;
    for (std::size_t j = 0; j < L; ++j) {
      Si[j] = sl * Si[j];
      t += Si[j] * a[j];
    }
    t *= f;
    for (std::size_t j = 0; j < L; ++j) Si[j] = pos ? Si[j] - t * a[j] : Si[j];
    const V g = pos ? 0.0 - t * h0 : splat(0.0);  // a = 0: step() adds 0.0 / rn * e
    s.w[i] += g / rn * e;
  }
  return y;
}

// AdaptiveKernel::step_qrdrls on v = C u (L > 1): L Givens rotations (a zero one skipped per lane),
// then the back substitution.
IMUBENCH_LANE_INLINE V qrdrls_step(Lanes& s, const double* v, double d) {
  const std::size_t L = s.L;
  V* R = s.M;
  V* p = s.p;
  V* x = s.x;
  const V y = dot_lanes(s, v);
  for (std::size_t j = 0; j < L; ++j) x[j] = splat(v[j]);
  V xd = splat(d);
  for (std::size_t i = 0; i < L; ++i) {
    for (std::size_t j = i; j < L; ++j) R[i * L + j] *= (*s.sl);
    p[i] *= (*s.sl);
  }
  for (std::size_t i = 0; i < L; ++i) {
    const V ai = R[i * L + i], b = x[i];
    const auto nz = b != splat(0.0);
    const V r = sqrt_lanes(ai * ai + b * b);
    const V c = ai / r, sn = b / r;
    for (std::size_t j = i; j < L; ++j) {
      const V rij = R[i * L + j], xj = x[j];
      R[i * L + j] = nz ? c * rij + sn * xj : rij;
      x[j] = nz ? -sn * rij + c * xj : xj;
    }
    const V pi = p[i];
    p[i] = nz ? c * pi + sn * xd : pi;
    xd = nz ? -sn * pi + c * xd : xd;
  }
  for (std::size_t ii = L; ii-- > 0;) {
    V t = p[ii];
    for (std::size_t j = ii + 1; j < L; ++j) t -= R[ii * L + j] * s.w[j];
    s.w[ii] = t / R[ii * L + ii];
  }
  return y;
}

// The whole record for kind K: shift x[k] into u (AdaptiveLimbFilter::step), v = C u for the rls
// family at L > 1 (as step_n computes it), one lane step.
template <AdaptiveKind K>
IMUBENCH_LANE_INLINE void run_body(Lanes& s, const double* x, const double* d, std::size_t n, double* y) {
  const std::size_t L = s.L;
  double* u = s.u.data();
  double* v = s.v.data();
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = L - 1; i > 0; --i) u[i] = u[i - 1];
    u[0] = x[k];
    V yk;
    if constexpr (K == AdaptiveKind::lms || K == AdaptiveKind::nlms || K == AdaptiveKind::mnlms) {
      yk = lms_step<K>(s, u, d[k]);
    } else if (L == 1) {
      if constexpr (K == AdaptiveKind::hrls)
        yk = hrls1_step(s, u[0], d[k]);
      else
        yk = qrdrls1_step(s, u[0], d[k]);
    } else {
      for (std::size_t i = 0; i < L; ++i) {
        double t = 0.0;
        for (std::size_t j = 0; j < L; ++j) t += s.dct[i * L + j] * u[j];
        v[i] = t;
      }
      if constexpr (K == AdaptiveKind::hrls)
        yk = hrls_step(s, v, d[k]);
      else
        yk = qrdrls_step(s, v, d[k]);
    }
    std::memcpy(y + k * W, &yk, sizeof yk);
  }
}

#define IMUBENCH_ADAPTIVE_LANES(NAME, TARGET)                                                    \
  TARGET void run_##NAME(Lanes& s, const double* x, const double* d, std::size_t n, double* y) { \
    switch (s.kind) {                                                                            \
      case AdaptiveKind::lms:                                                                    \
        return run_body<AdaptiveKind::lms>(s, x, d, n, y);                                       \
      case AdaptiveKind::nlms:                                                                   \
        return run_body<AdaptiveKind::nlms>(s, x, d, n, y);                                      \
      case AdaptiveKind::mnlms:                                                                  \
        return run_body<AdaptiveKind::mnlms>(s, x, d, n, y);                                     \
      case AdaptiveKind::hrls:                                                                   \
        return run_body<AdaptiveKind::hrls>(s, x, d, n, y);                                      \
      case AdaptiveKind::qrdrls:                                                                 \
        return run_body<AdaptiveKind::qrdrls>(s, x, d, n, y);                                    \
      case AdaptiveKind::rls:                                                                    \
        break;                                                                                   \
    }                                                                                            \
    throw std::logic_error("run_adaptive_lanes: rls has no lane kernel");                        \
  }

IMUBENCH_ADAPTIVE_LANES(baseline, )
#if defined(IMUBENCH_HAS_X86_LEVELS)
IMUBENCH_ADAPTIVE_LANES(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
IMUBENCH_ADAPTIVE_LANES(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#endif

// Lane l from kernels[l] (past the last kernel: a copy of the first, whose results are dropped).
void seed_lanes(Lanes& s, const std::vector<const AdaptiveKernel*>& kernels) {
  const AdaptiveKernel::LaneSeed first = kernels.front()->lane_seed();
  s.first = first.first;
  const std::size_t L = s.L;
  const bool square = s.kind == AdaptiveKind::hrls || s.kind == AdaptiveKind::qrdrls;
  if (square && L > 1) s.dct = first.dct.data();
  for (std::size_t l = 0; l < W; ++l) {
    const AdaptiveKernel::LaneSeed k = (l < kernels.size() ? kernels[l] : kernels.front())->lane_seed();
    if (k.p.kind != s.kind || k.L != L || k.first != s.first || k.w.size() != L)
      throw std::logic_error("run_adaptive_lanes: the kernels differ in kind or length, or one was not reset");
    (*s.mu)[l] = k.p.mu, (*s.eps)[l] = k.p.eps, (*s.rho)[l] = k.p.rho, (*s.sl)[l] = k.sl, (*s.sigma2)[l] = k.sigma2;
    for (std::size_t i = 0; i < L; ++i) s.w[i][l] = k.w[i];
    if (!square) continue;
    for (std::size_t i = 0; i < L * L; ++i) s.M[i][l] = k.M[i];
    for (std::size_t i = 0; i < L; ++i) s.p[i][l] = k.p_vec[i];
  }
}

}  // namespace

bool adaptive_kind_has_lanes(AdaptiveKind kind) { return kind != AdaptiveKind::rls; }

void run_adaptive_lanes(const std::vector<const AdaptiveKernel*>& kernels, const double* x, const double* d, std::size_t n, double* y,
                        IsaLevel level) {
  if (kernels.empty() || kernels.size() > W) throw std::invalid_argument("run_adaptive_lanes: 1 to kParamLanes kernels");
  Lanes s(kernels.front()->kind(), kernels.front()->lane_seed().L);
  seed_lanes(s, kernels);
#if defined(IMUBENCH_HAS_X86_LEVELS)
  if (level == IsaLevel::x86_64_v4 && cpu_runs(level)) return run_x86_64_v4(s, x, d, n, y);
  if (level == IsaLevel::x86_64_v3 && cpu_runs(level)) return run_x86_64_v3(s, x, d, n, y);
#endif
  (void)level;
  run_baseline(s, x, d, n, y);
}

}  // namespace imubench
