#!/usr/bin/env bash
# Set-up; the release pass; the sanitizer pass (AddressSanitizer + UBSan + float-cast-overflow).
#   scripts/test.sh [--no-asan]        ASAN_ALL=1 scripts/test.sh: every unit test under the sanitizers
# Each unit-test executable is built once, in one of the two passes (a second build of all of them
# does not fit CI's 15 minutes on 2 cores): the sanitizer pass takes, in order of what a memory error
# there would cost, the readers and their fuzz targets (test_datasets, fuzz_*), the config parser,
# run folder and engine (test_engine), the core math (test_core) and the synthesizer (test_synth);
# their code is sanitized, the algorithm families below them are linked from the release build
# (IMUBENCH_FAMILIES_FROM). The release pass builds and runs the families' own unit tests, the data
# and cli tests. ASAN_ALL=1 sanitizes the families too and runs every unit test there (about 13 more
# minutes of build on 2 cores).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan=1
[ "${1:-}" = "--no-asan" ] && asan=0
"$here/scripts/setup.sh"
asan_targets="test_datasets fuzz_csv fuzz_mat fuzz_model test_engine test_core test_synth"
release_unit="test_calibration test_detection test_fusion"
families_from=(-DIMUBENCH_FAMILIES_FROM="$here/build/release")
if [ "${ASAN_ALL:-0}" = 1 ]; then
  asan_targets="unit_tests" release_unit="" families_from=(-DIMUBENCH_FAMILIES_FROM=)
fi
[ "$asan" = 1 ] || { release_unit="unit_tests"; asan_targets=""; }
# every unit-test executable is in one pass (a new tests/ folder must be added to a list above)
for d in "$here"/tests/*/; do
  d=$(basename "$d")
  ls "$here/tests/$d"/*.cpp 2> /dev/null | grep -vq '_data\.cpp$' || continue
  [ "$d" = support ] || [ "$d" = fuzz ] || [ "$d" = data ] || [ "$d" = extra_algorithms ] && continue
  [[ " $asan_targets $release_unit " == *" test_$d "* || " $asan_targets $release_unit " == *" unit_tests "* ]] \
    || { echo "test.sh: test_$d is in neither pass" >&2; exit 1; }
done
t0=$(date +%s)
# shellcheck disable=SC2086
"$here/scripts/build.sh" release release_checks $release_unit
t1=$(date +%s)
echo "test.sh: release build took $((t1 - t0)) s"
# -L: the unit tests built here and the data and cli tests (a unit executable of the other pass is
# an unlabelled NOT_BUILT placeholder here; the fuzz targets are built only by the asan pass)
ctest --test-dir "$here/build/release" -L 'unit|data|cli' $([ -n "$asan_targets" ] && echo -LE fuzz) \
  --output-on-failure -j "$(nproc)"
t2=$(date +%s)
echo "test.sh: release tests took $((t2 - t1)) s"
if [ -n "$asan_targets" ]; then
  cmake --preset asan -S "$here" "${families_from[@]}" > /dev/null
  # shellcheck disable=SC2086
  "$here/scripts/build.sh" asan $asan_targets
  t3=$(date +%s)
  echo "test.sh: asan build took $((t3 - t2)) s"
  ASAN_OPTIONS=detect_leaks=0 ctest --test-dir "$here/build/asan" -L unit --output-on-failure -j "$(nproc)"
  echo "test.sh: asan unit tests took $(( $(date +%s) - t3 )) s"
fi
