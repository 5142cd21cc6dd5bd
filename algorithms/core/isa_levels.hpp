// The x86-64 micro-architecture levels that hot loops are built for (baseline SSE2, x86-64-v3 =
// AVX2, x86-64-v4 = AVX-512) and the one check of which of them this CPU runs. A loop is compiled
// once per level with IMUBENCH_TARGET_X86_64_V3 / _V4 and picked once per process; the project
// compiles with -ffp-contract=off, so elementwise IEEE arithmetic gives the same bits at every level.
// Off x86-64 (or without GCC's or Clang's target attributes) only the baseline exists.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#define IMUBENCH_HAS_X86_LEVELS 1
#define IMUBENCH_TARGET_X86_64_V3 __attribute__((target("arch=x86-64-v3")))
#define IMUBENCH_TARGET_X86_64_V4 __attribute__((target("arch=x86-64-v4")))
#else
// Elsewhere a variant built "for" a level is a copy of the baseline (pick_level never picks it).
#define IMUBENCH_TARGET_X86_64_V3
#define IMUBENCH_TARGET_X86_64_V4
#endif

namespace imubench {

enum class IsaLevel { baseline = 0, x86_64_v3 = 1, x86_64_v4 = 2 };

/// True when this CPU runs code built for `level`.
inline bool cpu_runs(IsaLevel level) {
#if defined(IMUBENCH_HAS_X86_LEVELS)
  __builtin_cpu_init();
  switch (level) {
    case IsaLevel::baseline: return true;
#if defined(__clang__)
    // Clang 14 knows no level names here: the features of each level that its compiled code uses.
    case IsaLevel::x86_64_v3:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
             __builtin_cpu_supports("bmi2");
    case IsaLevel::x86_64_v4:
      return cpu_runs(IsaLevel::x86_64_v3) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512cd");
#else
    case IsaLevel::x86_64_v3: return __builtin_cpu_supports("x86-64-v3");
    case IsaLevel::x86_64_v4: return __builtin_cpu_supports("x86-64-v4");
#endif
  }
  return false;
#else
  return level == IsaLevel::baseline;
#endif
}

/// Of one function built per level, the one for the highest level this CPU runs.
template <class F>
F pick_level(F baseline, F x86_64_v3, F x86_64_v4) {
  if (cpu_runs(IsaLevel::x86_64_v4)) return x86_64_v4;
  if (cpu_runs(IsaLevel::x86_64_v3)) return x86_64_v3;
  return baseline;
}

}  // namespace imubench
