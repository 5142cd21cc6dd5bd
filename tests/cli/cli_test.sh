#!/usr/bin/env bash
# End-to-end test of the imubench command: list, synth, apply (filter, detector, calibrator, and a
# dataset recording), correct, run/report, and the FILE:LINE error of a broken input. Usage: cli_test.sh IMUBENCH SRC_DIR
set -euo pipefail
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin" list > "$tmp/list.txt"
grep -q '^  kf ' "$tmp/list.txt" || fail "list lacks the filter kf"
grep -q '^  amvd ' "$tmp/list.txt" || fail "list lacks the detector amvd"
grep -q '^  ferraris1995 ' "$tmp/list.txt" || fail "list lacks the calibrator ferraris1995"
grep -q '^  anms ' "$tmp/list.txt" || fail "list lacks the tuner anms"
for sub in list run merge report synth apply correct score; do "$bin" "$sub" --help > /dev/null || fail "$sub --help"; done

# synth -> apply a filter and a detector: one output row per input row
"$bin" synth "$src/experiments/configs/smoke.toml" --out "$tmp/sig.csv" --cell 1 --trial 2
[ -f "$tmp/sig.json" ] || fail "no synth sidecar"
n_in=$(($(wc -l < "$tmp/sig.csv") - 1))
"$bin" apply kf "$tmp/sig.csv" --param alpha=100 --out "$tmp/kf.csv"
head -1 "$tmp/kf.csv" | grep -qx 't,qw,qx,qy,qz,angle_deg' || fail "kf header"
[ $(($(wc -l < "$tmp/kf.csv") - 1)) -eq "$n_in" ] || fail "kf rows"
"$bin" apply amvd "$tmp/sig.csv" --out "$tmp/amvd.csv"
head -1 "$tmp/amvd.csv" | grep -qx 't,score,active' || fail "amvd header"
[ $(($(wc -l < "$tmp/amvd.csv") - 1)) -eq "$n_in" ] || fail "amvd rows"
"$bin" apply madgwick "$tmp/sig.csv" > "$tmp/madgwick.csv"
head -1 "$tmp/madgwick.csv" | grep -qx 't,qw,qx,qy,qz' || fail "madgwick to stdout"

# a calibration session (labelled six positions) -> MODEL.json -> correct
cat > "$tmp/calib.toml" <<'TOML'
[source]
kind = "synth"
scenario = "calib_six_position"
preset = "calib_thesis"
TOML
"$bin" synth "$tmp/calib.toml" --out "$tmp/session.csv"
python3 - "$tmp/session.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
keep = [r for r in rows if r.get("set", "0") in ("", "0")]
cols = ["t", "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z", "label"]
with open(sys.argv[1].replace("session", "set0"), "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n"); w.writerow(cols)
    for r in keep: w.writerow([r[c] for c in cols])
PY
"$bin" apply ferraris1995 "$tmp/set0.csv" --out "$tmp/model.json" || fail "ferraris1995 apply failed: $(cat "$tmp/model.json")"
grep -q '"status": "ok"' "$tmp/model.json" || fail "model status: $(cat "$tmp/model.json")"
"$bin" correct "$tmp/set0.csv" --model "$tmp/model.json" --out "$tmp/corrected.csv"
python3 - "$tmp/corrected.csv" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["label"] in ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a")]
norms = [math.sqrt(sum(float(r["acc_" + a + "_m_s2"]) ** 2 for a in "xyz")) for r in rows]  # correct writes its units
mean = sum(norms) / len(norms)
assert abs(mean - 9.80665) < 0.05, f"corrected static |acc| = {mean}"
PY
# score: the calibration metrics of the model on its own session (a few mg: noise and the fit)
"$bin" score "$tmp/model.json" --truth "$tmp/set0.csv" --json "$tmp/model_score.json" > /dev/null
python3 - "$tmp/model_score.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["metrics"]
assert m["poses"] >= 6 and 0 < m["element_error"] < 0.02 and 0 < m["norm_rms"] < 0.02, m
PY

# a broken input names FILE:LINE
printf 't,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0,0,9.8\n0.025,0,0,zero,0,0,9.8\n' > "$tmp/bad.csv"
if "$bin" apply kf "$tmp/bad.csv" 2> "$tmp/err.txt"; then fail "a broken CSV was accepted"; fi
grep -q "bad.csv:3" "$tmp/err.txt" || fail "error does not name FILE:LINE: $(cat "$tmp/err.txt")"

# a dataset recording through its adapter, with the reference columns (skipped without the data root;
# CI=true requires it, as the data tests do)
data="${IMUBENCH_DATA:-$src/../shared/data}"
if [ -f "$data/wagyromag-rig/pitch_fast_slow_01.csv" ]; then
  "$bin" apply kf --dataset wagyromag_rig --recording 01 --param convention=rig --param alpha=5e5 --out "$tmp/rig_kf.csv"
  head -1 "$tmp/rig_kf.csv" | grep -qx 't,qw,qx,qy,qz,angle_deg,angle_ref_deg,rate_rms_deg_s' || fail "rig kf header: $(head -1 "$tmp/rig_kf.csv")"
  # the same scoring as orient_real (RMSE from sample 300 on): kf at alpha 5e5 on recording 01 is 3.19 deg there
  python3 - "$tmp/rig_kf.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))[300:]
e = [float(r["angle_deg"]) - float(r["angle_ref_deg"]) for r in rows if r["angle_ref_deg"] != "nan"]
rmse = math.sqrt(sum(x * x for x in e) / len(e))
assert 3.0 < rmse < 3.4, f"rig recording 01, kf alpha=5e5: RMSE {rmse} deg (orient_real: 3.19)"
open(sys.argv[1] + ".rmse", "w").write(repr(rmse))
PY
  # score computes the same RMSE with the study's metric and the rig's 300-sample warm-up
  "$bin" score "$tmp/rig_kf.csv" --dataset wagyromag_rig --recording 01 --json "$tmp/rig_score.json" > /dev/null
  python3 -c "import json; m = json.load(open('$tmp/rig_score.json'))['metrics']; r = float(open('$tmp/rig_kf.csv.rmse').read()); assert abs(m['angle_rmse'] - r) < 1e-9, (m, r)"
  "$bin" apply fsd --dataset wagyromag_rig --recording pitch_fast_slow_01 --param threshold=6 --param align=authors --out "$tmp/rig_fsd.csv"
  head -1 "$tmp/rig_fsd.csv" | grep -qx 't,score,active,angle_ref_deg,rate_rms_deg_s' || fail "rig fsd header"
  if "$bin" apply kf --dataset wagyromag_rig --recording 1 2> "$tmp/err.txt"; then fail "an ambiguous --recording was accepted"; fi
  grep -q "ambiguous" "$tmp/err.txt" || fail "ambiguous suffix message: $(cat "$tmp/err.txt")"
  if "$bin" apply kf "$tmp/sig.csv" --dataset wagyromag_rig --recording 01 2> /dev/null; then fail "input and --dataset together were accepted"; fi
else
  [ "${CI:-}" = true ] && fail "CI=true requires the data root: $data/wagyromag-rig is missing"
  echo "cli_test: SKIP apply --dataset (no $data/wagyromag-rig; set IMUBENCH_DATA)"
fi

# run + report re-render the same tables
"$bin" run "$src/experiments/configs/smoke.toml" --quick --out "$tmp/run" --quiet
cp "$tmp/run/tables/smoke.csv" "$tmp/before.csv"
"$bin" report "$tmp/run"
cmp -s "$tmp/before.csv" "$tmp/run/tables/smoke.csv" || fail "report changed the table"
echo "cli_test: all checks passed"
