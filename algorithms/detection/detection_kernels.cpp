#include "algorithms/detection/detection_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "algorithms/core/isa_levels.hpp"

namespace imubench::detection {

namespace {

// Plain loops: -O3 vectorises them at the width of the function they are inlined into. Without
// -fassociative-math the compiler keeps every lane's order of additions, which is what makes the
// variants agree.
#define IMUBENCH_INLINE inline __attribute__((always_inline))

// GCC vector types of the native width (the compiler does not vectorise the max reduction of a plain
// loop, nor keep eight lanes in one register on its own). Loads and stores go through memcpy.
typedef float v4f __attribute__((vector_size(16)));
typedef float v8f __attribute__((vector_size(32)));
typedef float v16f __attribute__((vector_size(64)));

// Eight lanes in V-wide pieces (V: 4 or 8 floats): each lane adds its terms in index order.
template <class V>
IMUBENCH_INLINE float sum_sq_ratio_body(const float* e, const float* inv, std::size_t n) {
  constexpr std::size_t W = sizeof(V) / sizeof(float), A = 8 / W;
  V lane[A] = {};
  std::size_t l = 0;
  for (; l + 8 <= n; l += 8)
    for (std::size_t j = 0; j < A; ++j) {
      V x, y;
      std::memcpy(&x, e + l + j * W, sizeof x);
      std::memcpy(&y, inv + l + j * W, sizeof y);
      const V r = x * y;
      lane[j] += r * r;
    }
  float acc = 0.0f;
  for (; l < n; ++l) acc += e[l] * inv[l] * e[l] * inv[l];
  for (std::size_t j = 0; j < A; ++j)
    for (std::size_t k = 0; k < W; ++k) acc += lane[j][k];
  return acc;
}

IMUBENCH_INLINE void inverse_floored_body(const float* noise, float floor, float* out, std::size_t n) {
  for (std::size_t l = 0; l < n; ++l) out[l] = 1.0f / std::max(noise[l], floor);
}

// max is exact and all values are >= 0, so the lanes' maxima in any grouping give the same value.
template <class V>
IMUBENCH_INLINE float update_noise_body(float* noise, const float* x, float a, float b, std::size_t n) {
  constexpr std::size_t W = sizeof(V) / sizeof(float);
  V m = {};
  std::size_t l = 0;
  for (; l + W <= n; l += W) {
    V nz, xx;
    std::memcpy(&nz, noise + l, sizeof nz);
    std::memcpy(&xx, x + l, sizeof xx);
    const V v = a * nz + b * xx;
    std::memcpy(noise + l, &v, sizeof v);
    m = m > v ? m : v;
  }
  float r = 0.0f;
  for (; l < n; ++l) {
    noise[l] = a * noise[l] + b * x[l];
    r = std::max(r, noise[l]);
  }
  for (std::size_t k = 0; k < W; ++k) r = std::max(r, m[k]);
  return r;
}

IMUBENCH_INLINE void max_rows_body(const float* a, const float* b, float* out, std::size_t n) {
  for (std::size_t l = 0; l < n; ++l) out[l] = std::max(a[l], b[l]);
}

// sqrt is correctly rounded in every form (the build has -fno-math-errno, so it vectorises).
IMUBENCH_INLINE void magnitudes_body(const double* c, float* row, std::size_t n) {
  for (std::size_t l = 0; l < n; ++l)
    row[l] = static_cast<float>(std::sqrt(c[2 * l] * c[2 * l] + c[2 * l + 1] * c[2 * l + 1]));
}

#define IMUBENCH_DETECTION_KERNELS(NAME, TARGET, SUM_V, NOISE_V)                                                                  \
  TARGET float sum_sq_ratio_##NAME(const float* e, const float* inv, std::size_t n) {                          \
    return sum_sq_ratio_body<SUM_V>(e, inv, n);                                                                       \
  }                                                                                                            \
  TARGET void inverse_floored_##NAME(const float* noise, float floor, float* out, std::size_t n) {             \
    inverse_floored_body(noise, floor, out, n);                                                                \
  }                                                                                                            \
  TARGET float update_noise_##NAME(float* noise, const float* x, float a, float b, std::size_t n) {            \
    return update_noise_body<NOISE_V>(noise, x, a, b, n);                                                               \
  }                                                                                                            \
  TARGET void max_rows_##NAME(const float* a, const float* b, float* out, std::size_t n) {                     \
    max_rows_body(a, b, out, n);                                                                               \
  }                                                                                                            \
  TARGET void magnitudes_##NAME(const double* c, float* row, std::size_t n) { magnitudes_body(c, row, n); }    \
  const DetectionKernels kernels_##NAME{#NAME,           sum_sq_ratio_##NAME, inverse_floored_##NAME,          \
                                       update_noise_##NAME, max_rows_##NAME, magnitudes_##NAME};

IMUBENCH_DETECTION_KERNELS(baseline, , v4f, v4f)
#if defined(IMUBENCH_HAS_X86_LEVELS)
IMUBENCH_DETECTION_KERNELS(x86_64_v3, IMUBENCH_TARGET_X86_64_V3, v8f, v8f)
IMUBENCH_DETECTION_KERNELS(x86_64_v4, IMUBENCH_TARGET_X86_64_V4, v8f, v16f)
#endif

}  // namespace

std::vector<const DetectionKernels*> detection_kernel_variants() {
  std::vector<const DetectionKernels*> v{&kernels_baseline};
#if defined(IMUBENCH_HAS_X86_LEVELS)
  if (cpu_runs(IsaLevel::x86_64_v3)) v.push_back(&kernels_x86_64_v3);
  if (cpu_runs(IsaLevel::x86_64_v4)) v.push_back(&kernels_x86_64_v4);
#endif
  return v;
}

const DetectionKernels& detection_kernels() {
  static const DetectionKernels* best = detection_kernel_variants().back();
  return *best;
}

}  // namespace imubench::detection
