#!/usr/bin/env bash
# Set-up; the release pass; the sanitizer pass (AddressSanitizer + UBSan + float-cast-overflow).
#   scripts/test.sh [--no-asan]
#   TEST_SH_ALONGSIDE=CMD scripts/test.sh: CMD runs after the release tests while the sanitizer
#                 pass builds in the background (.ci/run's checks: they use the release binary and
#                 leave cores idle that the build takes); a failing CMD fails the script
#   ASAN_ENGINE=1 scripts/test.sh: the engine, test_engine and fuzz_config sanitized too, the
#                 algorithm families linked from the release build (IMUBENCH_FAMILIES_FROM)
#   ASAN_ALL=1 scripts/test.sh: every unit test sanitized, the algorithm families too
# Each unit-test executable is built once, in one of the two passes. The sanitizer pass takes what
# fits CI's 15 minutes on 2 cores, in order of what a memory error there would cost: the readers and
# their fuzz targets (test_datasets, fuzz_csv/mat/model), the core math (test_core), the synthesizer
# (test_synth). The engine's tests and the config parser's fuzz target (fuzz_config) run in the
# release pass (a crash or hang is still found there, an invalid read only under ASAN_ENGINE); the
# families' unit tests too. Measured on a fresh clone (docs/status.md): ASAN_ENGINE adds about
# 4 minutes, ASAN_ALL more than 13.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan=1
[ "${1:-}" = "--no-asan" ] && asan=0
"$here/scripts/setup.sh"
asan_targets="test_datasets fuzz_csv fuzz_mat fuzz_model test_core test_synth"
release_unit="test_calibration test_detection test_fusion test_engine fuzz_config"
families_from=(-DIMUBENCH_FAMILIES_FROM=)
if [ "${ASAN_ENGINE:-0}" = 1 ]; then
  asan_targets="$asan_targets test_engine fuzz_config" release_unit="test_calibration test_detection test_fusion"
  families_from=(-DIMUBENCH_FAMILIES_FROM="$here/build/release")
fi
if [ "${ASAN_ALL:-0}" = 1 ]; then
  asan_targets="unit_tests" release_unit="" families_from=(-DIMUBENCH_FAMILIES_FROM=)
fi
[ "$asan" = 1 ] || { release_unit="unit_tests"; asan_targets=""; }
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
  cmake --preset asan -S "$here" "${families_from[@]}" > /dev/null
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
