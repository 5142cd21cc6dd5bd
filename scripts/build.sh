#!/usr/bin/env bash
# Configures and builds a preset (default release). Used by reproduce.sh, test.sh and bench.sh.
#   scripts/build.sh [PRESET] [TARGET...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
shift || true
extra=()
[ "${CI:-}" = "true" ] && extra+=(-DIMUBENCH_WERROR=ON)
cmake --preset "$preset" -S "$here" "${extra[@]}" > /dev/null
jobs="$(nproc)"
if [ $# -gt 0 ]; then
  cmake --build "$here/build/$preset" -j "$jobs" --target "$@"
else
  cmake --build "$here/build/$preset" -j "$jobs"
fi
