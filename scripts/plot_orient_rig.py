#!/usr/bin/env python3
"""Reference angle vs the estimates over time on a smooth and an intense segment of one Wagyromag
rig recording (docs/studies/orientation.md#tables-and-figures, as the thesis slides show), with
the FSD marker the gated filters switch on shaded.

Every curve is recomputed by `imubench apply ALG --dataset wagyromag_rig --recording ID` at the
filter's per-recording optimum for that recording in an orient_real run (the tuned point where the
row has a continuous tuner, else the best grid point): the parameters the whole-recording table
scores, not the TAGP. Segments follow the tables' rule: the longest stretch from sample 300 on whose
reference-rate RMS is < 20 deg/s (smooth) or > 50 deg/s (intense), cut to --window seconds around
its middle.

  plot_orient_rig.py RUN_DIR OUT_DIR --bin IMUBENCH [--recording pitch_fast_slow_01]
writes OUT_DIR/orient_rig_smooth.png and OUT_DIR/orient_rig_intense.png.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# (row label in orient_real, colour); Acc-Mag is the accelerometer angle every filter corrects.
ROWS = [("Acc-Mag", "0.65"), ("NLMS", "tab:green"), ("KF", "tab:blue"), ("G-KF", "tab:red"),
        ("Kalman dynamic", "tab:purple")]
SKIP = 300          # scored from this sample on (the tables' warm-up)
SMOOTH_BELOW = 20.0  # deg/s, orient_real_low
INTENSE_ABOVE = 50.0  # deg/s, orient_real_high


def optimum_params(trials_csv, recording):
    """label -> (algorithm, params text, value, stage) at this recording's optimum."""
    best = {}
    with open(trials_csv, newline="") as f:
        for r in csv.DictReader(f):
            if r["recording"] != recording or r["metric"] != "rmse_deg" or not r["status"].startswith("ok"):
                continue
            v = float(r["value"])
            lab = r["label"]
            cur = best.get(lab)
            tuned = r["stage"] == "tuned"
            # a tuned point is the row's optimum by definition (the table uses it)
            if cur is None or (tuned and cur[3] != "tuned") or (tuned == (cur[3] == "tuned") and v < cur[2]):
                best[lab] = (r["algorithm"], r["params"], v, r["stage"])
    return best


def apply(binary, algorithm, params, recording, out):
    cmd = [binary, "apply", algorithm, "--dataset", "wagyromag_rig", "--recording", recording, "--out", out]
    for kv in filter(None, params.split(";")):
        cmd += ["--param", kv]
    subprocess.run(cmd, check=True)
    with open(out, newline="") as f:
        return list(csv.DictReader(f))


def longest_run(mask, start):
    best, cur, best_end = 0, 0, -1
    for k in range(start, len(mask)):
        cur = cur + 1 if mask[k] else 0
        if cur > best:
            best, best_end = cur, k
    return (best_end - best + 1, best_end + 1) if best else None


def short(params):
    keep = [kv for kv in params.split(";") if kv and not kv.startswith(("convention=", "mode=", "offset_deg="))]
    out = []
    for kv in keep:
        k, v = kv.split("=", 1)
        try:
            out.append(f"{k}={float(v):.3g}")
        except ValueError:
            out.append(kv)
    return ", ".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--bin", required=True)
    ap.add_argument("--recording", default="pitch_fast_slow_01")
    ap.add_argument("--window", type=float, default=15.0, help="seconds shown per segment")
    a = ap.parse_args()
    best = optimum_params(os.path.join(a.run_dir, "trials.csv"), a.recording)
    missing = [lab for lab, _ in ROWS if lab not in best]
    if missing:
        sys.exit(f"plot_orient_rig: {a.run_dir}/trials.csv has no ok rows of {missing} for {a.recording}")
    os.makedirs(a.out_dir, exist_ok=True)
    curves = {}
    with tempfile.TemporaryDirectory() as tmp:
        for lab, _ in ROWS:
            alg, params, _, _ = best[lab]
            curves[lab] = apply(a.bin, alg, params, a.recording, os.path.join(tmp, "est.csv"))
        marker = apply(a.bin, "fsd", "threshold=6;align=authors", a.recording, os.path.join(tmp, "fsd.csv"))
    base = curves[ROWS[0][0]]
    t = [float(r["t"]) for r in base]
    ref = [float(r["angle_ref_deg"]) for r in base]
    rms = [float(r["rate_rms_deg_s"]) for r in base]
    active = [int(r["active"]) for r in marker]
    fs = (len(t) - 1) / (t[-1] - t[0])
    for name, mask, rule in (("smooth", [x < SMOOTH_BELOW for x in rms], f"rate RMS < {SMOOTH_BELOW:g} deg/s"),
                             ("intense", [x > INTENSE_ABOVE for x in rms], f"rate RMS > {INTENSE_ABOVE:g} deg/s")):
        run = longest_run(mask, SKIP)
        if run is None:
            sys.exit(f"plot_orient_rig: {a.recording} has no {name} samples ({rule}) from sample {SKIP} on")
        half = int(round(a.window * fs / 2))
        mid = (run[0] + run[1]) // 2
        k0, k1 = max(run[0], mid - half), min(run[1], mid + half)
        fig, ax = plt.subplots(figsize=(10, 4.8))
        # FSD marker (the gated filters' intense set) shaded
        k, labelled = k0, False
        while k < k1:
            if active[k]:
                j = k
                while j < k1 and active[j]:
                    j += 1
                ax.axvspan(t[k], t[min(j, len(t) - 1)], color="orange", alpha=0.15, lw=0,
                           label=None if labelled else "FSD marker: intense (6 dB, authors' frames)")
                labelled, k = True, j
            else:
                k += 1
        ax.plot(t[k0:k1], ref[k0:k1], color="k", lw=2.2, label="reference (potentiometer)")
        for lab, colour in ROWS:
            est = [float(r["angle_deg"]) for r in curves[lab]]
            err = [est[i] - ref[i] for i in range(k0, k1) if not math.isnan(ref[i])]
            seg = math.sqrt(sum(e * e for e in err) / len(err))
            _, params, whole, stage = best[lab]
            # Kalman dynamic and G-KF are the same filter tuned from different starts: dashed, so both show
            ax.plot(t[k0:k1], est[k0:k1], color=colour, lw=1.0 if lab == "Acc-Mag" else 1.4,
                    ls="--" if lab == "Kalman dynamic" else "-",
                    label=f"{lab} ({short(params) or 'no parameters'}): {seg:.2f} deg here, {whole:.2f} whole")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("pitch from the gravity axis (deg)")
        ax.set_title(f"Wagyromag rig {a.recording}, {name} segment ({rule}, samples {k0}-{k1 - 1})\n"
                     "each filter at its per-recording optimum of orient_real (whole recording; not the TAGP)",
                     fontsize=10)
        ax.legend(fontsize=7, loc="best")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        out = os.path.join(a.out_dir, f"orient_rig_{name}.png")
        fig.savefig(out, dpi=130)
        plt.close(fig)
        print(out)


if __name__ == "__main__":
    main()
