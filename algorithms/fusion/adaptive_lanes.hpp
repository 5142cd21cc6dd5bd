// Parameter lanes of the adaptive kernels (algorithms/core/param_lanes.hpp): up to kParamLanes
// AdaptiveKernels of one kind and length L, each with its own coefficients (lms family: μ, ε, ρ;
// hrls, qrdrls: λ and the P(0) that δ gives), stepped together on the same regressor and desired
// sequence, one kernel per SIMD lane. Each lane performs the operations of AdaptiveKernel::step in
// the same order, so it returns that kernel's outputs bit for bit (tests/fusion/test_param_lanes.cpp);
// a branch of step() (hrls: a = 0, qrdrls: a zero rotation) is a per-lane select of both results.
// rls is not laned: its covariance recursion runs in extended precision (x87 long double), which
// has no SIMD form, and in double it loses the digits adaptive_kernels.hpp documents.
#pragma once

#include <cstddef>
#include <vector>

#include "algorithms/core/isa_levels.hpp"
#include "algorithms/fusion/adaptive_kernels.hpp"

namespace imubench {

/// True for the kinds with a lane kernel: lms, nlms, mnlms, hrls, qrdrls.
bool adaptive_kind_has_lanes(AdaptiveKind kind);

/// Steps 1..kParamLanes kernels (after reset(), one kind and one L) over n samples: x[k] enters the
/// regressor as AdaptiveLimbFilter::step shifts it in (u = [x_k, x_{k−1}, ...], zeros before the
/// first sample), d[k] is the desired value; y[k * kParamLanes + i] is what kernels[i]->step would
/// return at sample k (columns past kernels.size() are undefined). The kernels are not changed.
void run_adaptive_lanes(const std::vector<const AdaptiveKernel*>& kernels, const double* x, const double* d, std::size_t n, double* y,
                        IsaLevel level);

}  // namespace imubench
