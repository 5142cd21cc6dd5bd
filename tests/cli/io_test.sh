#!/usr/bin/env bash
# Input and output that hold outside the repository (issues 16 and 17): each reproducer of the bad-
# input campaign gives a clear error on stderr; `correct` round-trips a known calibration in every
# unit and with several models; `score` scores a file of known error; --frame / --euler.
# Usage: io_test.sh IMUBENCH SRC_DIR
set -euo pipefail
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_error TEXT CMD...: the command fails and its stderr contains TEXT
expect_error() {
  local want="$1"; shift
  if "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"; then fail "accepted: $* (expected an error with: $want)"; fi
  grep -qF -- "$want" "$tmp/err.txt" || fail "$*: stderr lacks '$want': $(cat "$tmp/err.txt")"
}

# ---- reproducer 11: strict --shard, an unknown subcommand named
for bad in /2 1/-2 1.5/2 2/2/2 0/2 3/2 1/ 1/+2 " 1/2"; do
  expect_error "--shard '$bad'" "$bin" run "$src/experiments/configs/smoke.toml" --shard "$bad" --out "$tmp/never"
done
[ ! -e "$tmp/never" ] || fail "a rejected --shard wrote output"
expect_error "unknown subcommand 'bogus'" "$bin" bogus
expect_error "banana" "$bin" correct "$src/tests/data/generic_good.csv" --model "$src/tests/data/generic_good.csv" --gyr-unit banana

# ---- reproducer 9: non-finite and implausible input
python3 - "$tmp" <<'PY'
import math, sys
d = sys.argv[1]
def write(name, rows, header="t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z"):
    with open(f"{d}/{name}", "w") as f:
        f.write(header + "\n")
        for r in rows: f.write(",".join(str(x) for x in r) + "\n")
rest = [[k / 100, 0.01, -0.02, 0.005, 0.1, 0.2, 9.8] for k in range(400)]
write("good.csv", rest)
nan = [r[:] for r in rest]; nan[50][2] = float("nan"); write("nan.csv", nan)
inf = [r[:] for r in rest]; inf[70][5] = float("inf"); write("inf.csv", inf)
write("one.csv", rest[:1])
write("ms.csv", [[k * 10] + r[1:] for k, r in enumerate(rest)])
write("dps.csv", [[r[0], 150 * math.sin(k / 20), 0, 0] + r[4:] for k, r in enumerate(rest)])
write("g.csv", [r[:4] + [0.01, 0.02, 1.0] for r in rest])
write("mapped.csv", [r for r in rest], header="timestamp;gx;gy;gz;ax;ay;az")
with open(f"{d}/mapped.csv") as f: text = f.read()
open(f"{d}/mapped.csv", "w").write(text.replace(",", ";"))
PY
expect_error "nan.csv:52: gyr sample is not finite" "$bin" apply madgwick "$tmp/nan.csv"
expect_error "inf.csv:72: acc sample is not finite" "$bin" apply shod "$tmp/inf.csv"
"$bin" apply madgwick "$tmp/nan.csv" --nonfinite skip --out "$tmp/q_skip.csv" 2> "$tmp/err.txt"
grep -q "1 samples with non-finite values dropped" "$tmp/err.txt" || fail "skip not counted: $(cat "$tmp/err.txt")"
[ "$(($(wc -l < "$tmp/q_skip.csv") - 1))" -eq 399 ] || fail "--nonfinite skip row count"
"$bin" apply madgwick "$tmp/nan.csv" --nonfinite hold --out "$tmp/q_hold.csv" 2> /dev/null
! grep -qi "nan" "$tmp/q_hold.csv" || fail "--nonfinite hold left NaN in the output"
expect_error "at least 2 are needed" "$bin" apply madgwick "$tmp/one.csv"
expect_error "--time-unit" "$bin" apply madgwick "$tmp/ms.csv"
"$bin" apply madgwick "$tmp/ms.csv" --time-unit ms --out "$tmp/q_ms.csv" 2> /dev/null
expect_error "--fs 50 Hz contradicts the time column" "$bin" apply madgwick "$tmp/good.csv" --fs 50
expect_error "--gyr-unit dps" "$bin" apply madgwick "$tmp/dps.csv"
expect_error "--acc-unit g" "$bin" apply ferraris1995 "$tmp/g.csv"
"$bin" apply madgwick "$tmp/mapped.csv" --delimiter ';' --columns t=timestamp,gyr_x=gx,gyr_y=gy,gyr_z=gz,acc_x=ax,acc_y=ay,acc_z=az \
  --out "$tmp/q_mapped.csv" 2> /dev/null
cmp -s <(cut -d, -f2- "$tmp/q_mapped.csv") <("$bin" apply madgwick "$tmp/good.csv" 2> /dev/null | cut -d, -f2-) || fail "--columns/--delimiter give other results"

# ---- reproducer 11: a failed calibration says why on stderr
python3 - "$tmp/two_poses.csv" <<'PY'
import sys
with open(sys.argv[1], "w") as f:
    f.write("t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,label\n")
    for k in range(400):
        lab, acc = ("x_p", (9.8, 0, 0)) if k < 200 else ("x_a", (-9.8, 0, 0))
        f.write(f"{k / 100},0,0,0,{acc[0]},{acc[1]},{acc[2]},{lab}\n")
PY
expect_error "ferraris1995: calibration failed: failed" "$bin" apply ferraris1995 "$tmp/two_poses.csv" --out "$tmp/failed.json"

# ---- reproducer 10 and issue 17 item 1: correct in every unit, several models, units in the header
python3 - "$tmp" <<'PY'
import json, math, sys
d = sys.argv[1]
g = 9.80665
A = {"acc": [[1.02, 0.01, -0.02], [0.0, 0.98, 0.015], [0.0, 0.0, 1.01]],
     "gyr": [[1.05, 0.02, 0.0], [-0.01, 0.97, 0.0], [0.01, 0.0, 1.0]],
     "mag": [[1.1, 0.05, 0.0], [0.0, 0.9, 0.02], [0.0, 0.0, 1.05]]}
b = {"acc": [0.2, -0.1, 0.3], "gyr": [0.01, -0.02, 0.005], "mag": [5.0, -3.0, 8.0]}
out = {"acc": "m_s2", "gyr": "rad_s", "mag": "ut"}
for s in A:
    json.dump({"sensor": s, "valid": True, "status": "ok", "unit_in": "si", "unit_out": out[s], "A": A[s], "b": b[s]},
              open(f"{d}/model_{s}.json", "w"))
def mul(M, v): return [sum(M[i][j] * v[j] for j in range(3)) for i in range(3)]
truth = []
for k in range(300):
    a = k / 300 * 2 * math.pi
    acc = [g * math.sin(a) * 0.6, g * math.cos(a) * 0.6, g * 0.8]
    gyr = [0.3 * math.sin(3 * a), 0.2 * math.cos(2 * a), 0.1]
    mag = [20 * math.cos(a), 20 * math.sin(a), -40]
    truth.append((k / 100, acc, gyr, mag))
with open(f"{d}/truth.csv", "w") as f:
    f.write("t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z\n")
    for t, acc, gyr, mag in truth: f.write(",".join(repr(x) for x in [t] + gyr + acc + mag) + "\n")
scale = {"rad_s": 1, "dps": 180 / math.pi, "m_s2": 1, "g": 1 / g, "ut": 1, "gauss": 0.01, "nt": 1000}
for gu, au, mu in [("rad_s", "m_s2", "ut"), ("dps", "g", "gauss"), ("dps", "m_s2", "nt")]:
    with open(f"{d}/raw_{gu}_{au}_{mu}.csv", "w") as f:
        f.write("t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,note\n")
        for t, acc, gyr, mag in truth:
            y = [[(v + bb) * scale[u] for v, bb in zip(mul(A[s], x), b[s])] for s, x, u in (("gyr", gyr, gu), ("acc", acc, au), ("mag", mag, mu))]
            f.write(",".join(repr(x) for x in [t] + y[0] + y[1] + y[2]) + ",n\n")
PY
for units in "rad_s m_s2 ut" "dps g gauss" "dps m_s2 nt"; do
  set -- $units
  "$bin" correct "$tmp/raw_$1_$2_$3.csv" --gyr-unit "$1" --acc-unit "$2" --mag-unit "$3" \
    --model "$tmp/model_acc.json" --model "$tmp/model_gyr.json" --model "$tmp/model_mag.json" --out "$tmp/corr_$1.csv" 2> /dev/null
  head -1 "$tmp/corr_$1.csv" | grep -qx 't,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_ut,mag_y_ut,mag_z_ut,note' \
    || fail "correct header ($units): $(head -1 "$tmp/corr_$1.csv")"
  python3 - "$tmp/corr_$1.csv" "$tmp/truth.csv" "$units" <<'PY'
import csv, sys
c = list(csv.DictReader(open(sys.argv[1]))); t = list(csv.DictReader(open(sys.argv[2])))
assert len(c) == len(t)
worst = 0.0
for r, s in zip(c, t):
    for tri, u in (("gyr", "rad_s"), ("acc", "m_s2"), ("mag", "ut")):
        for ax in "xyz":
            worst = max(worst, abs(float(r[f"{tri}_{ax}_{u}"]) - float(s[f"{tri}_{ax}"])) / (1 + abs(float(s[f"{tri}_{ax}"]))))
assert worst < 1e-12, f"{sys.argv[3]}: round trip error {worst}"
print(f"io_test: correct round trip in {sys.argv[3]}: max relative error {worst:.2e}")
PY
done
# The corrected file reads back without flags (units from the header): a detector on it gives the
# truth's scores (to rounding: the corrected values differ from the truth by ~1e-16).
"$bin" apply amvd "$tmp/corr_dps.csv" --out "$tmp/a.csv" 2> /dev/null
"$bin" apply amvd "$tmp/truth.csv" --out "$tmp/b.csv" 2> /dev/null
python3 - "$tmp/a.csv" "$tmp/b.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) and max(abs(float(x["score"]) - float(y["score"])) for x, y in zip(a, b)) < 1e-9
PY
expect_error "a acc model is already given" "$bin" correct "$tmp/truth.csv" --model "$tmp/model_acc.json" --model "$tmp/model_acc.json"
expect_error "contradicts the header's unit suffix" "$bin" correct "$tmp/corr_dps.csv" --gyr-unit dps --model "$tmp/model_gyr.json"
python3 -c "
import json; m = json.load(open('$tmp/model_acc.json')); m['A'][2] = [0, 0, 0]; json.dump(m, open('$tmp/singular.json', 'w'))
m['A'][2] = [0, 0, float('nan')]; open('$tmp/nan.json', 'w').write(json.dumps(m))"
expect_error "singular.json: A is singular" "$bin" correct "$tmp/truth.csv" --model "$tmp/singular.json"
expect_error "nan.json:1: invalid JSON" "$bin" correct "$tmp/truth.csv" --model "$tmp/nan.json"
printf 't,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0,0,9.8\n\n0.01,0,0,0,5e-324,0,9.8\n' > "$tmp/blank.csv"
"$bin" correct "$tmp/blank.csv" --model "$tmp/model_acc.json" --out "$tmp/blank_out.csv" 2> /dev/null || fail "correct rejects a blank line or 5e-324"
printf 't,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0x1p3,0,9.8\n0.01,0,0,0,0,0,9.8\n' > "$tmp/hex.csv"
expect_error "hex.csv:2: column \"acc_x\": non-numeric field \"0x1p3\"" "$bin" correct "$tmp/hex.csv" --model "$tmp/model_acc.json"

# ---- issue 17 item 1: --frame and --euler
"$bin" apply madgwick "$tmp/good.csv" --euler --out "$tmp/enu.csv" 2> /dev/null
"$bin" apply madgwick "$tmp/good.csv" --frame ned --euler --out "$tmp/ned.csv" 2> /dev/null
head -1 "$tmp/ned.csv" | grep -qx 't,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg' || fail "--euler header"
python3 - "$tmp/enu.csv" "$tmp/ned.csv" <<'PY'
import csv, math, sys
e = list(csv.DictReader(open(sys.argv[1]))); n = list(csv.DictReader(open(sys.argv[2])))
def rot(q, v):
    w, x, y, z = q
    # v' = q v q*
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return [v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz, v[2] + w * tz + x * ty - y * tx]
for a, b in zip(e[::50], n[::50]):
    qe = [float(a[k]) for k in ("qw", "qx", "qy", "qz")]; qn = [float(b[k]) for k in ("qw", "qx", "qy", "qz")]
    for v in ([1, 0, 0], [0, 1, 0], [0, 0, 1]):
        ve, vn = rot(qe, v), rot(qn, v)
        assert max(abs(vn[0] - ve[1]), abs(vn[1] - ve[0]), abs(vn[2] + ve[2])) < 1e-12, (ve, vn)  # NED = (n, e, -u)
PY

# ---- issue 17 item 2: score a file of known error (a constant 2 deg heading and 1 deg tilt offset)
python3 - "$tmp" <<'PY'
import math, sys
d = sys.argv[1]
def qmul(a, b):
    w1, x1, y1, z1 = a; w2, x2, y2, z2 = b
    return (w1*w2 - x1*x2 - y1*y2 - z1*z2, w1*x2 + x1*w2 + y1*z2 - z1*y2, w1*y2 - x1*z2 + y1*w2 + z1*x2, w1*z2 + x1*y2 - y1*x2 + z1*w2)
def axis(ax, deg):
    h = math.radians(deg) / 2; s = math.sin(h)
    return (math.cos(h), s * ax[0], s * ax[1], s * ax[2])
with open(f"{d}/ref.csv", "w") as r, open(f"{d}/est.csv", "w") as e:
    r.write("t,qw,qx,qy,qz,movement,active_ref\n"); e.write("t,qw,qx,qy,qz,active,score\n")
    for k in range(1000):
        q = qmul(axis((0, 0, 1), k * 0.3), axis((1, 0, 0), 20 * math.sin(k / 50)))
        err = axis((0, 0, 1), 2.0) if k % 2 == 0 else axis((1, 0, 0), 1.0)  # earth-frame error, half heading, half tilt
        qe = qmul(err, q)
        mov = 1 if k >= 100 else 0          # the first 100 samples are outside the mask
        ref = 1 if (k // 100) % 2 else 0
        act = ref if k % 10 else 1 - ref    # 10 % of the samples wrong
        r.write(f"{k / 100},{q[0]!r},{q[1]!r},{q[2]!r},{q[3]!r},{mov},{ref}\n")
        e.write(f"{k / 100},{qe[0]!r},{qe[1]!r},{qe[2]!r},{qe[3]!r},{act},{ref + 0.5 * (k % 3)}\n")
PY
"$bin" score "$tmp/est.csv" --truth "$tmp/ref.csv" --json "$tmp/score.json" > "$tmp/score.txt"
cat "$tmp/score.txt"
python3 - "$tmp/score.json" <<'PY'
import json, math, sys
m = json.load(open(sys.argv[1]))["metrics"]
# 900 masked samples: heading error 2 deg on the even ones, tilt error 1 deg on the odd ones
assert abs(m["heading_rmse"] - math.sqrt(2 ** 2 / 2)) < 1e-9, m
assert abs(m["inclination_rmse"] - math.sqrt(1 / 2)) < 1e-9, m
assert abs(m["total_rmse"] - math.sqrt((4 + 1) / 2)) < 1e-9, m
assert m["scored_samples"] == 900, m
assert abs(m["accuracy"] - 0.9) < 1e-12 and abs(m["f1"] - 0.9) < 1e-12, m
assert 0.5 < m["auc"] <= 1.0, m
PY
expect_error "nothing to score" "$bin" score "$tmp/good.csv" --truth "$tmp/ref.csv"
expect_error "nothing to score" "$bin" score "$tmp/est.csv" --truth "$tmp/good.csv"
head -500 "$tmp/est.csv" | cut -d, -f1-5 > "$tmp/short.csv"
expect_error "499 rows, but the truth" "$bin" score "$tmp/short.csv" --truth "$tmp/ref.csv"
# ---- issue 17 item 5: a folder dataset (dataset.toml) in apply, score and a config
mkdir -p "$tmp/lab"
python3 - "$tmp/lab" <<'PY'
import math, sys
for r in ("walk_01", "walk_02"):
    with open(f"{sys.argv[1]}/{r}.csv", "w") as f:
        f.write("ms;gx;gy;gz;ax;ay;az;moving\n")
        for k in range(1200):
            mov = (k // 200) % 2
            s = math.sin(k / 7.0) if mov else 0.0
            f.write(f"{k * 10};{30 * s};{10 * s};0;{0.3 * s};0.02;{1.0 + 0.2 * s};{mov}\n")
PY
cat > "$tmp/lab/dataset.toml" <<'TOML'
delimiter = ";"
time_unit = "ms"
[units]
gyr = "dps"
acc = "g"
[columns]
t = "ms"
gyr_x = "gx"
gyr_y = "gy"
gyr_z = "gz"
acc_x = "ax"
acc_y = "ay"
acc_z = "az"
[truth]
active = "moving"
TOML
"$bin" apply amvd --dataset "folder:$tmp/lab" --recording 01 --out "$tmp/lab_amvd.csv"
"$bin" score "$tmp/lab_amvd.csv" --dataset "folder:$tmp/lab" --recording walk_01 --json "$tmp/lab_score.json" > /dev/null
python3 -c "import json, sys; m = json.load(open('$tmp/lab_score.json'))['metrics']; assert m['accuracy'] > 0.8, m"
cat > "$tmp/lab.toml" <<TOML
name = "lab"
study = "detection"
[source]
kind = "dataset"
dataset = "folder:$tmp/lab"
[metric]
name = "accuracy"
[[algorithm]]
name = "amvd"
label = "AMVD"
grid = { window = [5, 10] }
TOML
"$bin" run "$tmp/lab.toml" --out "$tmp/lab_run" --quiet
grep -q "walk_02" "$tmp/lab_run/trials.csv" || fail "the folder dataset's recordings are not in the run"
echo "io_test: all checks passed"
