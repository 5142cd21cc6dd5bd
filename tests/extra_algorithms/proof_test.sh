#!/usr/bin/env bash
# The proof that an algorithm is one .hpp/.cpp pair plus one registry line (docs/architecture.md):
# the three algorithms of this folder, compiled into imubench_extra and imubench_bench_extra by
# CMake alone, appear in `list`, run from a config, reach its table and have benchmarks.
#   proof_test.sh IMUBENCH_EXTRA IMUBENCH_BENCH_EXTRA
set -euo pipefail
bin=$1 bench=$2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "proof_test: $*" >&2; exit 1; }

list=$("$bin" list)
for name in extra_tilt extra_rate_energy extra_sphere_bias; do
  grep -q "$name" <<< "$list" || fail "'$name' is not in imubench list"
done
for cfg in orient detect calib; do
  "$bin" run "$here/$cfg.toml" --out "$tmp/$cfg" --threads 2 --quiet
  table="$tmp/$cfg/tables/extra_$cfg.csv"
  [ -f "$table" ] || fail "$cfg: no table $table"
done
grep -q '^Extra tilt,' "$tmp/orient/tables/extra_orient.csv" || fail "the extra filter has no row in its table"
grep -q '^Extra rate energy,' "$tmp/detect/tables/extra_detect.csv" || fail "the extra detector has no row in its table"
grep -q '^Extra sphere bias,' "$tmp/calib/tables/extra_calib.csv" || fail "the extra calibrator has no row in its table"
# A row with a number (not every trial failed).
awk -F, '$1 == "Extra tilt" && $2 != "nan" && $2 != "" {ok = 1} END {exit !ok}' "$tmp/orient/tables/extra_orient.csv" ||
  fail "the extra filter's row has no number"
benches=$("$bench" --benchmark_list_tests)
grep -q '/extra_tilt' <<< "$benches" || fail "no benchmark of extra_tilt"
grep -q '/extra_rate_energy' <<< "$benches" || fail "no benchmark of extra_rate_energy"
grep -q '/extra_sphere_bias' <<< "$benches" || fail "no benchmark of extra_sphere_bias"
echo "proof_test: the three extra algorithms are listed, run, tabled and benchmarked"
