#!/usr/bin/env bash
# End to end on a thesis config (orient_synthetic, --quick): `run --with` adds a registered
# algorithm's row on the base run's work items and ranks it in every table; `compare` pairs two runs;
# the figure script draws the rank diagrams; bad flags are errors that name them.
#   compare_test.sh IMUBENCH SRC_DIR
set -euo pipefail
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cfg="$src/experiments/configs/thesis/orient_synthetic.toml"

"$bin" run "$cfg" --quick --out "$tmp/base" --quiet
"$bin" run "$cfg" --quick --base "$tmp/base" --out "$tmp/with" --quiet --with mahony --label "Mahony (6D)" \
  --param mode=6d --grid kp=logspace:-2:1:7 --grid ki=0,0.01,0.1
python3 - "$tmp/base" "$tmp/with" <<'PY'
import csv, json, sys
base, with_ = sys.argv[1], sys.argv[2]
for cell in ("low", "high", "mixed"):
    stem = f"orient_synthetic_{cell}"
    rows = list(csv.DictReader(open(f"{with_}/tables/{stem}.csv")))
    old = list(csv.DictReader(open(f"{base}/tables/{stem}.csv")))
    assert [r["algorithm"] for r in rows] == [r["algorithm"] for r in old] + ["Mahony (6D)"], stem
    # the base rows are the base run's, to the last digit
    for a, b in zip(old, rows):
        assert a["ours_mean"] == b["ours_mean"] and a["ci95_lo"] == b["ci95_lo"], (stem, a["algorithm"])
    new = rows[-1]
    assert float(new["ours_mean"]) > 0 and new["vs_best"] in ("tied", "distinct", "best"), new
    assert float(new["ci95_lo"]) <= float(new["ours_mean"]) <= float(new["ci95_hi"]), new
    ranks = {r["label"]: float(r["average_rank"]) for r in csv.DictReader(open(f"{with_}/tables/{stem}_ranks.csv"))}
    assert "Mahony (6D)" in ranks and len(ranks) == len(rows), stem
    assert abs(sum(ranks.values()) - len(ranks) * (len(ranks) + 1) / 2) < 1e-9, "average ranks must sum to k(k+1)/2"
    md = open(f"{with_}/tables/{stem}.md").read()
    assert "added by `imubench run --with`" in md and "Friedman" in md and "Kendall" in md, stem
m = json.load(open(f"{with_}/manifest.json"))["algorithm_thread_time_s"]
assert m["Mahony (6D)"] > 0 and all(v == 0 for k, v in m.items() if k != "Mahony (6D)"), m
PY

# compare: the with-run against its base (every shared row identical), and a run of another grid
"$bin" compare "$tmp/base" "$tmp/with" --json "$tmp/same.json" > "$tmp/same.md"
grep -q "Δ = B − A" "$tmp/same.md" || fail "compare prints no table"
sed 's/^grid_stride = 3/grid_stride = 2/' "$cfg" > "$tmp/finer.toml"
IMUBENCH_WORKSPACE="$src" "$bin" run "$tmp/finer.toml" --quick --out "$tmp/finer" --quiet
"$bin" compare "$tmp/base" "$tmp/finer" --json - > "$tmp/finer.json"
python3 - "$tmp/same.json" "$tmp/finer.json" <<'PY'
import json, sys
same, finer = (json.load(open(p)) for p in sys.argv[1:])
assert same["paired_work_items"] == 24 and len(same["rows"]) == 54, (same["paired_work_items"], len(same["rows"]))
assert all(r["diff"] == 0 and r["wilcoxon_p"] == 1 for r in same["rows"]), "a reused row changed"
rows = {(r["cell"], r["label"]): r for r in finer["rows"]}
assert rows[("intensity=low", "Acc-Mag")]["diff"] == 0, "Acc-Mag has no parameter: a finer grid cannot change it"
# Other grid points move the grid rows' optima: some differences, each inside its own interval.
moved = [r for r in finer["rows"] if r["diff"] != 0]
assert moved and all(r["diff_ci95"][0] <= r["diff"] <= r["diff_ci95"][1] for r in moved), moved[:2]
PY

# the rank diagrams of the with-run's tables
mkdir -p "$tmp/res/thesis"
cp "$tmp/with/tables/"orient_synthetic_*.csv "$tmp/res/thesis/"
/usr/bin/python3 "$src/scripts/plot_results.py" "$tmp/res" > /dev/null
for cell in low high mixed; do
  [ -s "$tmp/res/figures/orient_synthetic_${cell}_ranks.png" ] || fail "no rank diagram for $cell"
done

# bad input: the row flags without --with, an unknown algorithm, a base of another config, a metric no row has
if "$bin" run "$cfg" --quick --label x 2> "$tmp/err.txt"; then fail "--label without --with was accepted"; fi
grep -q -- "--with" "$tmp/err.txt" || fail "--label without --with: $(cat "$tmp/err.txt")"
if "$bin" run "$cfg" --quick --base "$tmp/base" --out "$tmp/bad" --with nosuch 2> "$tmp/err.txt"; then fail "an unknown algorithm was accepted"; fi
grep -q "unknown algorithm 'nosuch'" "$tmp/err.txt" || fail "unknown algorithm: $(cat "$tmp/err.txt")"
if "$bin" run "$cfg" --quick --base "$tmp/finer" --out "$tmp/bad" --with mahony 2> "$tmp/err.txt"; then fail "a base of another config was accepted"; fi
grep -q "ran another text" "$tmp/err.txt" || fail "base of another config: $(cat "$tmp/err.txt")"
if "$bin" run "$cfg" --base "$tmp/base" --out "$tmp/bad" --with mahony 2> "$tmp/err.txt"; then fail "a full run on a --quick base was accepted"; fi
grep -q "is a --quick run" "$tmp/err.txt" || fail "quick mismatch: $(cat "$tmp/err.txt")"
if "$bin" compare "$tmp/base" "$tmp/with" --metric nosuch 2> "$tmp/err.txt"; then fail "an unknown metric was accepted"; fi
grep -q "metric 'nosuch'" "$tmp/err.txt" || fail "unknown metric: $(cat "$tmp/err.txt")"
echo "compare_test: all checks passed"
