// The value type of the parameter-lane kernels (param_lanes.hpp): one double per lane in a GCC
// vector of kParamLanes doubles, lowered to the widest registers of the level each function is
// built for (one AVX-512 register, two AVX2 or four SSE2 ones). Its operators are elementwise IEEE,
// a scalar operand is converted to a vector of copies (exact), a comparison gives a LaneMask and
// `mask ? a : b` selects per lane. Included only by the lane kernels' .cpp files.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algorithms/core/param_lanes.hpp"

// The helpers take and return vectors by value; they are always inlined into the per-level
// functions, so the psABI note on passing AVX-512 vectors without AVX-512 never applies.
#pragma GCC diagnostic ignored "-Wpsabi"
#define IMUBENCH_LANE_INLINE inline __attribute__((always_inline))

namespace imubench::lanes {

inline constexpr std::size_t W = kParamLanes;

// Aliasing doubles (the state is copied in and out of double arrays). Under GCC aligned as a
// double: GCC caps a vector type's alignment at the widest register of the level a function is
// built for, so memory the baseline code allocates would not give the AVX-512 code the 64 bytes
// aligned loads assume. Clang lays the type out once per file (64 bytes, whatever the level) and
// drops an alignment attribute in template arguments, so there it keeps its own alignment. Both
// drop the attributes of V as a template argument: containers hold LaneSlot instead.
#if defined(__clang__)
typedef double V __attribute__((vector_size(W * sizeof(double)), may_alias));
#else
typedef double V __attribute__((vector_size(W * sizeof(double)), aligned(alignof(double)), may_alias));
#endif
/// Storage of one V in a container: 64-byte aligned, so a V read through it is aligned under both.
struct alignas(64) LaneSlot {
  double lane[W];
};
static_assert(sizeof(LaneSlot) == sizeof(V));
typedef std::int64_t LaneMask __attribute__((vector_size(W * sizeof(double))));
static_assert(sizeof(V) == W * sizeof(double));

IMUBENCH_LANE_INLINE V splat(double x) {
  V v;
  for (std::size_t l = 0; l < W; ++l) v[l] = x;
  return v;
}
// Correctly rounded in every form (-fno-math-errno: no errno path keeps it scalar).
IMUBENCH_LANE_INLINE V sqrt_lanes(V x) {
  for (std::size_t l = 0; l < W; ++l) x[l] = std::sqrt(x[l]);
  return x;
}
// |x|: clears the sign bit, exact.
IMUBENCH_LANE_INLINE V abs_lanes(V x) {
  for (std::size_t l = 0; l < W; ++l) x[l] = std::abs(x[l]);
  return x;
}

}  // namespace imubench::lanes
