#!/usr/bin/env bash
# data/manifest.tsv against the copies in the data root (scripts/fetch_data.sh --verify): skipped
# without a data root, except under CI=true. Usage: data_manifest_test.sh SRC_DIR
set -euo pipefail
src="$1"
root="${IMUBENCH_DATA:-$src/../shared/data}"
if [ ! -d "$root" ]; then
  [ "${CI:-}" = true ] && { echo "FAIL: CI=true requires the data root $root"; exit 1; }
  echo "data_manifest_test: SKIP (no data root $root; set IMUBENCH_DATA)"
  exit 0
fi
"$src/scripts/fetch_data.sh" --verify "$root"
