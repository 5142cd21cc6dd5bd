// Parameter lanes (docs/architecture.md#parameter-lanes): a filter evaluates several parameter sets
// on one signal at once, one per SIMD lane, in struct-of-arrays loops over kParamLanes lanes inside
// each sample step. The loops are compiled once per x86-64 level (isa_levels.hpp) with the project's
// -ffp-contract=off: elementwise IEEE arithmetic (sums, products, quotients, square roots) gives the
// bits of the scalar path at every level; a branch of the scalar path becomes a per-lane select of
// the two results; a transcendental call (not exact in SIMD) would stay per lane.
#pragma once

#include <cstddef>

#include "algorithms/core/isa_levels.hpp"

namespace imubench {

/// Lanes per kernel call: one AVX-512 register of doubles (two AVX2 ones, four SSE2 ones). A batch of
/// fewer parameter sets fills the rest with copies of its first lane and drops their results.
inline constexpr std::size_t kParamLanes = 8;

/// The level the lane kernels run at: the highest this CPU runs, unless lowered by set_param_lane_level.
IsaLevel param_lane_level();
/// Tests and benchmarks: run the lane kernels at `level` (at most what the CPU runs; clamped to it).
void set_param_lane_level(IsaLevel level);

}  // namespace imubench
