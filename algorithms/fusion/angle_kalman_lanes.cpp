#include "algorithms/fusion/angle_kalman_lanes.hpp"

#include <cstring>
#include <stdexcept>

#include "algorithms/core/lane_vector.hpp"

namespace imubench {

namespace {

using lanes::abs_lanes;
using lanes::LaneMask;
using lanes::splat;
using lanes::V;
constexpr std::size_t W = lanes::W;

// One lane per filter: the state, the last gains, and the model P froze under.
struct KalmanLanes {
  V th, b, p00, p01, p11, k0, k1;
  V f_dt, f_qth, f_qb, f_r;
  LaneMask frozen, allow;
  V q_th[2], q_b[2], r[2];
};

// |after − before| <= tol |after| (AngleKalman::settled).
IMUBENCH_LANE_INLINE LaneMask settled(V before, V after) { return abs_lanes(after - before) <= AngleKalman::kFreezeTol * abs_lanes(after); }

IMUBENCH_LANE_INLINE bool every_lane(LaneMask m) {
  std::int64_t all = -1;
  for (std::size_t l = 0; l < W; ++l) all &= m[l];
  return all != 0;
}

// AngleKalman::step of every lane on one sample with noise set `set`.
IMUBENCH_LANE_INLINE void step_lanes(KalmanLanes& s, double w, double z, double dt, int set, bool joseph) {
  const V q_th = s.q_th[set], q_b = s.q_b[set], r = s.r[set];
  const LaneMask same =
      s.frozen & (abs_lanes(dt - s.f_dt) <= AngleKalman::kDtTol * s.f_dt) & (q_th == s.f_qth) & (q_b == s.f_qb) & (r == s.f_r);
  // The steady map (AngleKalman::steady); when every lane takes it, nothing else changes.
  const V a = 1.0 - s.k0, ad = a * dt, e = 1.0 + s.k1 * dt;
  const V u0 = ad * w + s.k0 * z, u1 = s.k1 * (z - dt * w);
  const V t_steady = (a * s.th - ad * s.b) + u0;
  const V b_steady = (e * s.b - s.k1 * s.th) + u1;
  if (every_lane(same)) {
    s.th = t_steady, s.b = b_steady;
    return;
  }
  // The full step (AngleKalman::full_step).
  const V th_pred = s.th + dt * (w - s.b);
  V p00 = s.p00, p01 = s.p01, p11 = s.p11, k0, k1;
  kalman_update_covariance(p00, p01, p11, dt, q_th, q_b, r, joseph, k0, k1);
  const V y = z - th_pred;
  const V t_full = th_pred + k0 * y, b_full = s.b + k1 * y;
  const LaneMask freeze = ~same & s.allow & settled(s.p00, p00) & settled(s.p01, p01) & settled(s.p11, p11);
  s.th = same ? t_steady : t_full;
  s.b = same ? b_steady : b_full;
  s.k0 = same ? s.k0 : k0, s.k1 = same ? s.k1 : k1;
  s.p00 = same ? s.p00 : p00, s.p01 = same ? s.p01 : p01, s.p11 = same ? s.p11 : p11;
  s.f_dt = freeze ? splat(dt) : s.f_dt;
  s.f_qth = freeze ? q_th : s.f_qth, s.f_qb = freeze ? q_b : s.f_qb, s.f_r = freeze ? r : s.f_r;
  s.frozen = same | freeze;
}

IMUBENCH_LANE_INLINE void run_body(KalmanLanes& s, const double* w, const double* z, const double* dt, const std::uint8_t* set,
                                   std::size_t n, bool joseph, double* th) {
  for (std::size_t k = 0; k < n; ++k) {
    step_lanes(s, w[k], z[k], dt[k], set != nullptr && set[k] != 0 ? 1 : 0, joseph);
    std::memcpy(th + k * W, &s.th, sizeof s.th);
  }
}

#define IMUBENCH_KALMAN_LANES(NAME, TARGET)                                                                                          \
  TARGET void run_##NAME(KalmanLanes& s, const double* w, const double* z, const double* dt, const std::uint8_t* set, std::size_t n, \
                         bool joseph, double* th) {                                                                                  \
    run_body(s, w, z, dt, set, n, joseph, th);                                                                                       \
  }

IMUBENCH_KALMAN_LANES(baseline, )
#if defined(IMUBENCH_HAS_X86_LEVELS)
IMUBENCH_KALMAN_LANES(x86_64_v3, IMUBENCH_TARGET_X86_64_V3)
IMUBENCH_KALMAN_LANES(x86_64_v4, IMUBENCH_TARGET_X86_64_V4)
#endif

}  // namespace

void run_angle_kalman_lanes(const std::vector<const AngleKalman*>& filters, const AngleKalmanLaneNoise& noise, const double* w,
                            const double* z, const double* dt, const std::uint8_t* set, std::size_t n, bool joseph, double* th,
                            IsaLevel level) {
  if (filters.empty() || filters.size() > W) throw std::invalid_argument("run_angle_kalman_lanes: 1 to kParamLanes filters");
  KalmanLanes s{};
  for (std::size_t l = 0; l < W; ++l) {
    const std::size_t src = l < filters.size() ? l : 0;  // the padding lanes copy the first
    const AngleKalman& f = *filters[src];
    if (f.frozen) throw std::invalid_argument("run_angle_kalman_lanes: a filter was stepped after init");
    s.th[l] = f.th, s.b[l] = f.b, s.p00[l] = f.p00, s.p01[l] = f.p01, s.p11[l] = f.p11, s.k0[l] = f.k0, s.k1[l] = f.k1;
    s.frozen[l] = 0, s.allow[l] = f.allow_freeze ? -1 : 0;
    for (int c = 0; c < 2; ++c) s.q_th[c][l] = noise.q_th[c][src], s.q_b[c][l] = noise.q_b[c][src], s.r[c][l] = noise.r[c][src];
  }
#if defined(IMUBENCH_HAS_X86_LEVELS)
  if (level == IsaLevel::x86_64_v4 && cpu_runs(level)) return run_x86_64_v4(s, w, z, dt, set, n, joseph, th);
  if (level == IsaLevel::x86_64_v3 && cpu_runs(level)) return run_x86_64_v3(s, w, z, dt, set, n, joseph, th);
#endif
  (void)level;
  run_baseline(s, w, z, dt, set, n, joseph, th);
}

}  // namespace imubench
