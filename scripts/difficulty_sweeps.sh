#!/usr/bin/env bash
# The difficulty sweeps (docs/synth.md): run experiments/configs/beyond/difficulty_{orientation,
# detection}.toml and write their score-and-rank tables and figures.
#   scripts/difficulty_sweeps.sh BIN RESULTS          full: RESULTS/beyond/difficulty_*.{csv,md,png}
#   scripts/difficulty_sweeps.sh BIN RESULTS --quick  the [quick] form: RESULTS/beyond/difficulty_*_quick.*
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin=$1
res=$2
quick=("${@:3}")
suffix=""
[ ${#quick[@]} -gt 0 ] && suffix="_quick"
mkdir -p "$res/beyond"
for study in orientation detection; do
  name="difficulty_$study"
  ts=$(date +%s)
  "$bin" run "$here/experiments/configs/beyond/$name.toml" --out "$res/runs/$name$suffix" --progress=none "${quick[@]}"
  echo "difficulty_sweeps.sh: $name$suffix took $(( $(date +%s) - ts )) s"
  /usr/bin/python3 "$here/scripts/difficulty_report.py" "$res/runs/$name$suffix" "$res/beyond/$name$suffix"
done
