#!/usr/bin/env bash
# Set-up; the release pass; the sanitizer pass (AddressSanitizer + UBSan + float-cast-overflow).
#   scripts/test.sh [--no-asan]
#   TEST_SH_ALONGSIDE=CMD scripts/test.sh: CMD runs after the release tests while the sanitizer
#                 pass builds in the background (.ci/run's checks: they use the release binary and
#                 leave cores idle that the build takes); a failing CMD fails the script
#   ASAN_ALL=1 scripts/test.sh: every unit test sanitized, the algorithm families too
# Each unit-test executable is built once, in one of the two passes. The sanitizer pass takes what
# fits CI's 15 minutes on 2 cores: everything but the algorithm families, which it links from the
# release build (IMUBENCH_FAMILIES_FROM) — the readers and their fuzz targets (test_datasets,
# fuzz_*, the config parser's fuzz_config), the engine (test_engine), the core math (test_core),
# the synthesizer (test_synth). The families' unit tests (test_calibration, test_detection,
# test_fusion) run in the release pass; ASAN_ALL sanitizes them too (measured in docs/status.md).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan=1
[ "${1:-}" = "--no-asan" ] && asan=0
"$here/scripts/setup.sh"
asan_targets="test_datasets fuzz_csv fuzz_mat fuzz_model fuzz_config test_core test_synth test_engine"
release_unit="test_calibration test_detection test_fusion"
families_from=(-DIMUBENCH_FAMILIES_FROM="$here/build/release")
if [ "${ASAN_ALL:-0}" = 1 ]; then
  asan_targets="unit_tests" release_unit="" families_from=(-DIMUBENCH_FAMILIES_FROM=)
fi
[ "$asan" = 1 ] || { release_unit="unit_tests"; asan_targets=""; }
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
ctest --test-dir "$here/build/release" -L 'unit|data|cli' $([ -n "$asan_targets" ] && echo -LE fuzz) \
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
  ASAN_OPTIONS=detect_leaks=0 ctest --test-dir "$here/build/asan" -L unit --output-on-failure -j "$(nproc)"
  echo "test.sh: asan unit tests took $(( $(date +%s) - t3 )) s"
fi
