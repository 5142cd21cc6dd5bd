#!/usr/bin/env bash
# Google Benchmark over every registered algorithm and the synthesizer; writes JSON to
# results/bench/latest.json and prints ns/sample (or solve time) beside the committed baseline.
# Timings are reported, never asserted. The full run repeats every benchmark three times in random
# order and the table keeps each one's fastest repetition: this VM has slow periods (host-level,
# up to +20 % on the divider-heavy filters) that a single repetition can land in.
#   scripts/bench.sh [--short] [--update-baseline] [--filter REGEX]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
min_time=0.2
repetitions=3
update=0
filter="."
while [ $# -gt 0 ]; do
  case "$1" in
    --short) min_time=0.02; repetitions=1 ;;
    --update-baseline) update=1 ;;
    --filter) filter="$2"; shift ;;
    *) echo "bench.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
"$here/scripts/setup.sh" > /dev/null
"$here/scripts/build.sh" release imubench_bench
mkdir -p "$here/results/bench"
out="$here/results/bench/latest.json"
"$here/build/release/bench/imubench_bench" --benchmark_min_time="$min_time" --benchmark_filter="$filter" \
  --benchmark_repetitions="$repetitions" --benchmark_enable_random_interleaving="$([ "$repetitions" -gt 1 ] && echo true || echo false)" \
  --benchmark_out="$out.tmp" --benchmark_out_format=json > /dev/null
mv "$out.tmp" "$out"
python3 "$here/scripts/bench_table.py" "$out" "$here/results/bench/baseline.json"
if [ "$update" = 1 ]; then
  cp "$out" "$here/results/bench/baseline.json.tmp" && mv "$here/results/bench/baseline.json.tmp" "$here/results/bench/baseline.json"
  echo "bench.sh: baseline updated (results/bench/baseline.json)"
fi
