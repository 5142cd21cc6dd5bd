// The inner loops of the fsd/ltsd engine (spectral_common.cpp), built once per x86-64 level
// (baseline SSE2, x86-64-v3 = AVX2, x86-64-v4 = AVX-512) and chosen once per process from the CPU.
// Every variant computes the same bits: the arithmetic is elementwise IEEE (products, sums and
// quotients; ISO C++ mode compiles with -ffp-contract=off, so no fused multiply-add appears) or
// exact (max), and the one floating-point reduction keeps eight fixed lanes whatever the
// vector width. Test: DetectionKernels.EveryIsaGivesTheSameBits.
#pragma once

#include <cstddef>
#include <vector>

namespace imubench::detection {

struct DetectionKernels {
  const char* isa;
  /// Σ (e[l] inv[l])² in eight interleaved lanes (lane k: l ≡ k mod 8) summed in lane order, then
  /// the tail; a fixed order, so the value does not depend on the vector width.
  float (*sum_sq_ratio)(const float* e, const float* inv, std::size_t n);
  /// out[l] = 1 / max(noise[l], floor).
  void (*inverse_floored)(const float* noise, float floor, float* out, std::size_t n);
  /// noise[l] <- a noise[l] + b x[l]; returns the maximum of the new noise (0 if all are <= 0).
  float (*update_noise)(float* noise, const float* x, float a, float b, std::size_t n);
  /// out[l] = max(a[l], b[l]) (out may alias a or b).
  void (*max_rows)(const float* a, const float* b, float* out, std::size_t n);
  /// row[l] = float(sqrt(re² + im²)) of the interleaved complex values c[2l], c[2l + 1].
  void (*magnitudes)(const double* c, float* row, std::size_t n);
};

/// The fastest variant this CPU runs (the baseline off x86).
const DetectionKernels& detection_kernels();
/// Every variant this CPU runs, baseline first (for the equality test and the benchmark).
std::vector<const DetectionKernels*> detection_kernel_variants();

}  // namespace imubench::detection
