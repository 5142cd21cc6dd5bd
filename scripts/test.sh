#!/usr/bin/env bash
# Set-up; the release pass; the sanitizer pass.
#   scripts/test.sh [--no-asan]
#   TEST_SH_ALONGSIDE=CMD scripts/test.sh: CMD runs after the release tests while the sanitizer
#                 pass builds in the background (.ci/run's checks: they use the release binary and
#                 leave cores idle that the build takes); a failing CMD fails the script
#   ASAN_ALL=1 scripts/test.sh: every unit-test executable in the sanitizer pass (over CI's 15
#                 minutes: docs/status.md)
# The release pass is GCC -O3, the compiler and flags of the published numbers; the sanitizer pass
# is Clang (AddressSanitizer + UBSan with float-cast-overflow, -O1), which compiles it in about 0.8
# of GCC's time, and a second compiler finds what one accepts (docs/architecture.md#two-compilers).
# Each unit-test executable runs in one of the two passes. The sanitizer pass takes what fits CI's
# 15 minutes on 2 cores, in order of what a memory error there would cost: the readers and their
# fuzz targets (test_datasets, fuzz_csv/mat/model), the core math (test_core), the synthesizer
# (test_synth). The release pass runs the engine's tests, the config parser's fuzz target
# (fuzz_config) and the families' unit tests, whose bit-equality checks (parameter lanes, ISA
# levels, batch = streaming) are about the code that writes the tables.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan=1
[ "${1:-}" = "--no-asan" ] && asan=0
"$here/scripts/setup.sh"
asan_targets="test_datasets fuzz_csv fuzz_mat fuzz_model test_core test_synth"
release_unit="test_calibration test_detection test_fusion test_engine fuzz_config"
[ "${ASAN_ALL:-0}" = 1 ] && { asan_targets="unit_tests" release_unit=""; }
[ "$asan" = 1 ] || { release_unit="unit_tests"; asan_targets=""; }
# A build tree of the sanitizer pass configured with another compiler starts afresh.
if [ -f "$here/build/asan/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang' "$here/build/asan/CMakeCache.txt"; then
  rm -rf "$here/build/asan"
fi
# the fuzz targets each pass builds: each pass's ctest leaves out the other pass's (labels unit;fuzz)
fuzz_in() {
  for t in fuzz_csv fuzz_mat fuzz_model fuzz_config; do
    [[ " $1 " == *" $t "* || " $1 " == *" unit_tests "* ]] && printf '%s|' "$t"
  done
  return 0
}
asan_fuzz=$(fuzz_in "$asan_targets") release_fuzz=$(fuzz_in "$release_unit")
# every unit-test executable (tests/CMakeLists.txt's list) is built in one of the two passes
cmake --preset release -S "$here" > /dev/null
for t in $(cat "$here/build/release/unit_test_targets.txt"); do
  [[ " $asan_targets $release_unit " == *" $t "* || " $asan_targets $release_unit " == *" unit_tests "* ]] \
    || { echo "test.sh: $t is in neither pass (add it to a list above)" >&2; exit 1; }
done
t0=$(date +%s)
# shellcheck disable=SC2086
"$here/scripts/build.sh" release release_checks $release_unit
t1=$(date +%s)
echo "test.sh: release build took $((t1 - t0)) s"
# The sanitizer pass builds in the background while the release tests run (ctest leaves most of
# the two cores idle); its log is shown when it is done.
asan_pid=""
if [ -n "$asan_targets" ]; then
  # shellcheck disable=SC2086
  "$here/scripts/build.sh" asan $asan_targets > "$here/build/asan-build.log" 2>&1 &
  asan_pid=$!
  trap '[ -n "$asan_pid" ] && kill "$asan_pid" 2> /dev/null || true' EXIT
fi
# -L: the unit tests built here and the data and cli tests (a unit executable of the other pass is
# an unlabelled NOT_BUILT placeholder here; the fuzz targets are built only by the asan pass)
ctest --test-dir "$here/build/release" -L 'unit|data|cli' ${asan_fuzz:+-E "^(${asan_fuzz%|})\$"} \
  --output-on-failure -j "$(nproc)"
t2=$(date +%s)
echo "test.sh: release tests took $((t2 - t1)) s"
if [ -n "${TEST_SH_ALONGSIDE:-}" ]; then
  bash -c "$TEST_SH_ALONGSIDE"
  echo "test.sh: alongside ($TEST_SH_ALONGSIDE) took $(( $(date +%s) - t2 )) s"
fi
if [ -n "$asan_pid" ]; then
  status=0
  wait "$asan_pid" || status=$?
  asan_pid=""
  tail -n 3 "$here/build/asan-build.log"
  [ "$status" = 0 ] || { cat "$here/build/asan-build.log"; echo "test.sh: asan build failed" >&2; exit 1; }
  t3=$(date +%s)
  echo "test.sh: asan build done $((t3 - t1)) s after the release build"
  ASAN_OPTIONS=detect_leaks=0 ctest --test-dir "$here/build/asan" -L unit ${release_fuzz:+-E "^(${release_fuzz%|})\$"} \
    --output-on-failure -j "$(nproc)"
  echo "test.sh: asan unit tests took $(( $(date +%s) - t3 )) s"
fi
