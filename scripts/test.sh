#!/usr/bin/env bash
# Set-up, release build, every test (ctest); then the asan preset's unit-labelled tests.
#   scripts/test.sh [--no-asan]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
asan=1
[ "${1:-}" = "--no-asan" ] && asan=0
"$here/scripts/setup.sh"
t0=$(date +%s)
"$here/scripts/build.sh" release
t1=$(date +%s)
echo "test.sh: release build took $((t1 - t0)) s"
ctest --test-dir "$here/build/release" --output-on-failure -j "$(nproc)"
t2=$(date +%s)
echo "test.sh: release tests took $((t2 - t1)) s"
if [ "$asan" = 1 ]; then
  # AddressSanitizer + UBSan over the unit tests of the libraries below the algorithm families
  # (core math, synthesizer, readers): their targets alone are built, so the sanitizer pass fits
  # CI's budget; ASAN_ALL=1 scripts/test.sh runs every unit-test target under the sanitizers.
  # The fuzz targets of the readers are labelled unit too: ctest fails on a labelled test whose
  # executable was not built, so they are always in the list.
  unit_targets="test_core test_synth test_datasets fuzz_csv fuzz_mat fuzz_model"
  if [ "${ASAN_ALL:-0}" = 1 ]; then
    unit_targets="$(cd "$here/tests" && for d in */; do d=${d%/}; case "$d" in support|data|configs|cli|fuzz) continue ;; esac; ls "$d"/*.cpp 2>/dev/null | grep -vq '_data\.cpp$' && echo "test_$d"; done | sort -u) fuzz_csv fuzz_mat fuzz_model"
  fi
  # shellcheck disable=SC2086
  "$here/scripts/build.sh" asan $unit_targets
  ASAN_OPTIONS=detect_leaks=0 ctest --test-dir "$here/build/asan" -L unit --output-on-failure -j "$(nproc)"
  echo "test.sh: asan build + unit tests took $(( $(date +%s) - t2 )) s"
fi
