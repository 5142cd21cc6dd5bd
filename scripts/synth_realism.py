#!/usr/bin/python3
"""Realism evidence: statistics of the real recordings beside the same statistics of the synthesizer.

For each statistic, the real recordings' value (median over recordings), the synthetic preset's
(median over trials), their ratio and the band the ratio must stay in (docs/synth.md, "Realism"):
  rig      Wagyromag rig (12 recordings, 40 Hz) vs preset rig: rest noise per axis (counts), the
           reference rate's rms in the smooth and the intense segments, Acc-Mag RMSE whole / slow /
           fast (orient_real's scoring; synthetic: the mixed class under the same segment rules);
  gait     PyShoe foot recordings (28, 200 Hz) vs preset thesis with placement = "foot": stride
           frequency, stance fraction, |omega| and |a| peaks per stride, stride-to-stride variation
           of the stride time (walking and running trials apart);
  3-D      BROAD undisturbed rotations (285.714 Hz) vs random_rotation_3d + mems16: |omega|
           percentiles over the movement;
  calib    imucal's Ferraris session (static sections) vs calib_six_position + calib_thesis: rest
           noise per triad;
  twin     BROAD trial 01's trajectory-driven twin (scripts/synth_twin.py), when OUT's folder holds
           its twin.csv: per-axis residuals, reported without a band.
Writes OUT.csv, OUT.md and OUT.png. --check recomputes the synthetic side only (the real values
are read from OUT.csv) and exits 1 when a ratio leaves its band.

usage: scripts/synth_realism.py [--out results/synth/realism] [--check] [--imubench BIN] [--trials N]
"""
import argparse
import csv
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthlib as sl  # noqa: E402

FS_RIG = 40.0
NOISE, KINEMATIC, FITTED = (0.5, 2.0), (2 / 3, 1.5), (0.9, 1.1)  # ratio bands (synthetic / real)


# ---------------------------------------------------------------- shared statistics
def centred_rms(x, n=41):
    """RMS over a centred window of n samples (the rig's segment rule, experiments/datasets)."""
    k = np.ones(n) / n
    return np.sqrt(np.convolve(x * x, k, mode="same"))


def strides(acc, gyr, fs):
    """Stride statistics of a foot-mounted IMU: stance = smoothed |omega| < 0.8 rad/s for >= 50 ms;
    a stride runs from one stance onset to the next (0.5-2.5 s). Returns per-stride arrays."""
    w = np.convolve(np.linalg.norm(gyr, axis=1), np.ones(int(0.05 * fs)) / int(0.05 * fs), mode="same")
    a = np.linalg.norm(acc, axis=1)
    still = w < 0.8
    edges = np.flatnonzero(np.diff(still.astype(int)) == 1) + 1
    onsets = [e for e in edges if still[e:e + int(0.05 * fs)].all()]
    out = {"T": [], "stance": [], "w_pk": [], "a_pk": []}
    for s, e in zip(onsets[:-1], onsets[1:]):
        T = (e - s) / fs
        if 0.5 <= T <= 2.5:
            out["T"].append(T)
            out["stance"].append(still[s:e].mean())
            out["w_pk"].append(np.degrees(np.linalg.norm(gyr[s:e], axis=1).max()))
            out["a_pk"].append(a[s:e].max() / 9.80665)
    return {k: np.array(v) for k, v in out.items()}


def gait_summary(st):
    """One trial: stride frequency, stance fraction, peaks (medians) and the stride time's CV
    (strides within 20 % of the median: turns and stops excluded)."""
    if len(st["T"]) < 5:
        return None
    T = st["T"]
    med = np.median(T)
    steady = T[np.abs(T / med - 1) < 0.2]
    return {"f": 1 / med, "stance": np.median(st["stance"]), "w_pk": np.median(st["w_pk"]),
            "a_pk": np.median(st["a_pk"]), "cv": steady.std() / steady.mean()}


def rates_percentiles(gyr, mask):
    w = np.degrees(np.linalg.norm(gyr[mask], axis=1))
    return np.percentile(w, [50, 90, 99])


# ---------------------------------------------------------------- real recordings
def read_rig(path, lut):
    with open(path) as f:
        f.readline()
        header = f.readline().strip().rstrip(";").split(";")
        rows = [[float(x) for x in line.strip().rstrip(";").split(";")] for line in f
                if len(line.strip().rstrip(";").split(";")) == len(header)]
    a = np.array(rows)
    col = {h: i for i, h in enumerate(header)}
    raw = a[:, col["Angle"]].astype(int)
    ang = np.where(raw > 0, lut[np.clip(raw, 0, len(lut) - 1)], np.nan)
    return a, col, ang


def leading_rest(ang):
    """Until the reference angle leaves its initial median by 2 degrees, minus 10 samples."""
    med = np.nanmedian(ang[:20])
    out = np.nonzero(np.abs(ang - med) > 2.0)[0]
    return max((out[0] if len(out) else len(ang)) - 10, 0)


def real_rig(data, r):
    rig = os.path.join(data, "wagyromag-rig")
    lut_rows = list(csv.DictReader(open(os.path.join(rig, "angle_lut.csv"))))
    lut = np.zeros(max(int(x["raw"]) for x in lut_rows) + 1)
    for x in lut_rows:
        lut[int(x["raw"])] = float(x["angle_deg"])
    noise = {f"{t}_{ax}": [] for t in "AGH" for ax in "xyz"}
    slow, fast = [], []
    for p in sorted(glob.glob(os.path.join(rig, "pitch_fast_slow_*.csv"))):
        a, col, ang = read_rig(p, lut)
        end = leading_rest(ang)
        if end >= 20:
            for t in "AGH":
                for ax in "xyz":
                    noise[f"{t}_{ax}"].append(a[:end, col[t + ax]].std())
        rate = np.gradient(np.nan_to_num(ang, nan=np.nanmedian(ang))) * FS_RIG
        rr = centred_rms(rate)
        slow.append(np.sqrt(np.mean(rate[rr < 20.0] ** 2)))
        fast.append(np.sqrt(np.mean(rate[rr > 50.0] ** 2)))
    for t, name in zip("AGH", ("acc", "gyr", "mag")):
        for ax in "xyz":
            r[f"rig_{name}_rest_sd_{ax}"] = np.median(noise[f"{t}_{ax}"])
    r["rig_rate_rms_slow"], r["rig_rate_rms_fast"] = np.median(slow), np.median(fast)


def real_accmag(binary, r):
    for seg, mask in sl.MASKS.items():
        rows, _ = sl.run_config(binary, sl.accmag_rig_config(mask))
        r[f"rig_accmag_{seg}"] = sl.optimum(rows, "Acc-Mag")[""][0]


def real_gait(data, r):
    from scipy.io import loadmat
    per = {"walk": [], "run": []}
    for p in sorted(glob.glob(os.path.join(data, "pyshoe-vicon", "*.mat"))):
        m = loadmat(p)
        imu = np.asarray(m["imu"], float)
        g = gait_summary(strides(imu[:, :3], imu[:, 3:], 200.0))
        if g:
            per["run" if g["f"] >= 1.15 else "walk"].append(g)
    for kind, gs in per.items():
        for k in ("f", "stance", "w_pk", "a_pk", "cv"):
            r[f"gait_{kind}_{k}"] = np.median([g[k] for g in gs])
        r[f"gait_{kind}_n"] = len(gs)


def real_broad(data, r):
    from scipy.io import loadmat
    for speed in ("slow", "fast"):
        ps = []
        for p in sorted(glob.glob(os.path.join(data, "broad", f"*undisturbed_{speed}_rotation*.mat"))):
            m = loadmat(p)
            ps.append(rates_percentiles(np.asarray(m["imu_gyr"], float), np.asarray(m["movement"]).ravel().astype(bool)))
        for q, v in zip((50, 90, 99), np.median(ps, axis=0)):
            r[f"broad_{speed}_p{q}"] = v


def real_calib(data, r):
    base = os.path.join(data, "calibration", "imucal-ferraris")
    rows = np.array([[float(x) for x in line.split(",")] for line in open(os.path.join(base, "example_ferraris_session.csv")).readlines()[1:]])
    sec = json.load(open(os.path.join(base, "example_ferraris_session_list.json")))
    acc, gyr = [], []
    for name in ("x_p", "x_a", "y_p", "y_a", "z_p", "z_a"):
        s = rows[sec[name]["start"]:sec[name]["end"]]
        gyr.append(s[:, 1:4].std(axis=0))           # deg/s
        acc.append(s[:, 4:7].std(axis=0) / 9.80665e-3)  # mg
    r["calib_acc_rest_sd"], r["calib_gyr_rest_sd"] = np.median(acc), np.median(gyr)


# ---------------------------------------------------------------- synthetic series
def synth_csv(binary, text, trial, tmp):
    cfg, out = os.path.join(tmp, "cfg.toml"), os.path.join(tmp, f"s{trial}.csv")
    with open(cfg, "w") as f:
        f.write(text)
    subprocess.run([binary, "synth", cfg, "--out", out, "--trial", str(trial)], check=True)
    with open(out) as f:
        head = f.readline().strip().split(",")
    skip = {"label", "true_activity"}
    cols = [i for i, h in enumerate(head) if h not in skip]
    arr = np.loadtxt(out, delimiter=",", skiprows=1, usecols=cols, ndmin=2)
    return {head[i]: arr[:, j] for j, i in enumerate(cols)}


def src(scenario, preset, extra="", fs=40.0, duration=60.0):
    return (f'master_seed = 21\n[source]\nkind = "synth"\nscenario = "{scenario}"\npreset = "{preset}"\n'
            f'fs_hz = {fs}\nduration_s = {duration}\n{extra}')


def synth_rig(binary, trials, tmp, r):
    noise = {f"{t}_{ax}": [] for t in ("acc", "gyr", "mag") for ax in "xyz"}
    slow, fast = [], []
    for i in range(trials):
        s = synth_csv(binary, src("limb_pitch", "rig", 'output_units = "counts"\n[synth.limb_pitch]\nintensity = "mixed"\n'), i, tmp)
        rest = s["true_active"] == 0
        for t in ("acc", "gyr", "mag"):
            for ax in "xyz":
                noise[f"{t}_{ax}"].append(s[f"{t}_{ax}"][rest].std())
        rate = np.degrees(s["true_angle_rate_rad_s"])
        act = s["true_active"] == 1
        rr = centred_rms(rate)
        slow.append(np.sqrt(np.mean(rate[act & (rr < 20.0)] ** 2)))
        fast.append(np.sqrt(np.mean(rate[act & (rr > 50.0)] ** 2)))
    for t in ("acc", "gyr", "mag"):
        for ax in "xyz":
            r[f"rig_{t}_rest_sd_{ax}"] = np.median(noise[f"{t}_{ax}"])
    r["rig_rate_rms_slow"], r["rig_rate_rms_fast"] = np.median(slow), np.median(fast)
    for seg, mask in sl.MASKS.items():
        rows, _ = sl.run_config(binary, sl.accmag_synth_config("rig", {}, classes=("mixed",), mask=mask))
        r[f"rig_accmag_{seg}"] = sl.optimum(rows, "Acc-Mag")["intensity=mixed"][0]


def synth_gait(binary, trials, tmp, r):
    for kind in ("walk", "run"):
        gs = []
        for i in range(trials):
            extra = (f'[synth.daily_activity]\nplacement = "foot"\nweights = {{ {kind} = 1.0 }}\nfirst_rest_s = 3.0\n'
                     'rest_gap_s = [1.0, 2.0]\n')
            s = synth_csv(binary, src("daily_activity", "thesis", extra, fs=200.0), i, tmp)
            acc = np.stack([s[f"acc_{a}"] for a in "xyz"], axis=1)
            gyr = np.stack([s[f"gyr_{a}"] for a in "xyz"], axis=1)
            g = gait_summary(strides(acc, gyr, 200.0))
            if g:
                gs.append(g)
        for k in ("f", "stance", "w_pk", "a_pk", "cv"):
            r[f"gait_{kind}_{k}"] = np.median([g[k] for g in gs])
        r[f"gait_{kind}_n"] = len(gs)


def synth_broad(binary, trials, tmp, r):
    for speed in ("slow", "fast"):
        ps = []
        for i in range(trials):
            s = synth_csv(binary, src("random_rotation_3d", "mems16", f'[synth.random_rotation_3d]\nspeed = "{speed}"\n',
                                      fs=285.714, duration=120.0), i, tmp)
            gyr = np.stack([s[f"gyr_{a}"] for a in "xyz"], axis=1)
            ps.append(rates_percentiles(gyr, s["true_active"] == 1))
        for q, v in zip((50, 90, 99), np.median(ps, axis=0)):
            r[f"broad_{speed}_p{q}"] = v


def synth_calib(binary, trials, tmp, r):
    acc, gyr = [], []
    for i in range(trials):
        s = synth_csv(binary, src("calib_six_position", "calib_thesis", "[synth.calib_six_position]\nsets = 1\n"), i, tmp)
        for lo, hi in pose_spans(s):
            acc.append(np.std([s[f"acc_{a}"][lo:hi] for a in "xyz"], axis=1) / 9.80665e-3)
            gyr.append(np.degrees(np.std([s[f"gyr_{a}"][lo:hi] for a in "xyz"], axis=1)))
    r["calib_acc_rest_sd"], r["calib_gyr_rest_sd"] = np.median(acc), np.median(gyr)


def pose_spans(s):
    """Index spans of the still samples (no true rotation), at least 2 s long."""
    still = np.linalg.norm(np.stack([s[f"true_omega_b_{a}"] for a in "xyz"]), axis=0) == 0
    edges = np.flatnonzero(np.diff(np.r_[0, still.astype(int), 0]))
    return [(a, b) for a, b in zip(edges[::2], edges[1::2]) if b - a >= 80]


# ---------------------------------------------------------------- the table
ROWS = [  # key, group, statistic, unit, band, preset
    ("rig_acc_rest_sd_x", "rig", "acc rest sd, x", "counts", NOISE, "rig"),
    ("rig_acc_rest_sd_y", "rig", "acc rest sd, y", "counts", NOISE, "rig"),
    ("rig_acc_rest_sd_z", "rig", "acc rest sd, z", "counts", NOISE, "rig"),
    ("rig_gyr_rest_sd_x", "rig", "gyro rest sd, x", "counts", None, "rig"),
    ("rig_gyr_rest_sd_y", "rig", "gyro rest sd, y", "counts", None, "rig"),
    ("rig_gyr_rest_sd_z", "rig", "gyro rest sd, z", "counts", None, "rig"),
    ("rig_mag_rest_sd_x", "rig", "mag rest sd, x", "counts", NOISE, "rig"),
    ("rig_mag_rest_sd_y", "rig", "mag rest sd, y", "counts", NOISE, "rig"),
    ("rig_mag_rest_sd_z", "rig", "mag rest sd, z", "counts", NOISE, "rig"),
    ("rig_rate_rms_slow", "rig", "reference rate rms, smooth segments (< 20 dps rule)", "dps", KINEMATIC, "rig"),
    ("rig_rate_rms_fast", "rig", "reference rate rms, intense segments (> 50 dps rule)", "dps", KINEMATIC, "rig"),
    ("rig_accmag_whole", "rig", "Acc-Mag RMSE, whole", "deg", FITTED, "rig"),
    ("rig_accmag_slow", "rig", "Acc-Mag RMSE, smooth segments", "deg", FITTED, "rig"),
    ("rig_accmag_fast", "rig", "Acc-Mag RMSE, intense segments", "deg", FITTED, "rig"),
    ("gait_walk_f", "gait", "walking: stride frequency", "Hz", KINEMATIC, "thesis, foot"),
    ("gait_walk_stance", "gait", "walking: stance fraction", "1", KINEMATIC, "thesis, foot"),
    ("gait_walk_w_pk", "gait", "walking: |omega| peak per stride", "dps", KINEMATIC, "thesis, foot"),
    ("gait_walk_a_pk", "gait", "walking: |a| peak per stride", "g", KINEMATIC, "thesis, foot"),
    ("gait_walk_cv", "gait", "walking: stride-time CV (stride to stride)", "1", NOISE, "thesis, foot"),
    ("gait_run_f", "gait", "running: stride frequency", "Hz", KINEMATIC, "thesis, foot"),
    ("gait_run_stance", "gait", "running: stance fraction", "1", KINEMATIC, "thesis, foot"),
    ("gait_run_w_pk", "gait", "running: |omega| peak per stride", "dps", KINEMATIC, "thesis, foot"),
    ("gait_run_a_pk", "gait", "running: |a| peak per stride", "g", KINEMATIC, "thesis, foot"),
    ("gait_run_cv", "gait", "running: stride-time CV (stride to stride)", "1", NOISE, "thesis, foot"),
    ("broad_slow_p50", "3-D", "slow rotation: |omega| median", "dps", KINEMATIC, "mems16"),
    ("broad_slow_p90", "3-D", "slow rotation: |omega| 90th percentile", "dps", KINEMATIC, "mems16"),
    ("broad_slow_p99", "3-D", "slow rotation: |omega| 99th percentile", "dps", KINEMATIC, "mems16"),
    ("broad_fast_p50", "3-D", "fast rotation: |omega| median", "dps", KINEMATIC, "mems16"),
    ("broad_fast_p90", "3-D", "fast rotation: |omega| 90th percentile", "dps", KINEMATIC, "mems16"),
    ("broad_fast_p99", "3-D", "fast rotation: |omega| 99th percentile", "dps", KINEMATIC, "mems16"),
    ("calib_acc_rest_sd", "calib", "acc rest sd (static poses)", "mg", None, "calib_thesis"),
    ("calib_gyr_rest_sd", "calib", "gyro rest sd (static poses)", "dps", None, "calib_thesis"),
]


def synthetic(binary, trials):
    r = {}
    with tempfile.TemporaryDirectory() as tmp:
        synth_rig(binary, trials, tmp, r)
        synth_gait(binary, trials, tmp, r)
        synth_broad(binary, max(4, trials // 3), tmp, r)
        synth_calib(binary, max(4, trials // 3), tmp, r)
    return r


def real(binary, data):
    r = {}
    real_rig(data, r)
    real_accmag(binary, r)
    real_gait(data, r)
    real_broad(data, r)
    real_calib(data, r)
    return r


def table(real_v, syn_v):
    out = []
    for key, group, stat, unit, band, preset in ROWS:
        rv, sv = real_v[key], syn_v[key]
        ratio = sv / rv if rv else float("nan")
        ok = band is None or band[0] <= ratio <= band[1]
        out.append({"group": group, "statistic": stat, "unit": unit, "real": f"{rv:.4g}", "synthetic": f"{sv:.4g}",
                    "preset": preset, "ratio": f"{ratio:.3f}", "band": "" if band is None else f"[{band[0]:.3g}, {band[1]:.3g}]",
                    "in_band": "" if band is None else ("yes" if ok else "NO"), "key": key})
    return out


def write(rows, out, twin):
    with open(out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    lines = ["# Realism: real recordings vs the synthesizer", "",
             "Ratio = synthetic / real (medians over recordings and over synthetic trials); a band is what "
             "`ctest -R synth_realism_bands` enforces. Regenerated by `scripts/synth_realism.py` (docs/synth.md, \"Realism\").", "",
             "| group | statistic | unit | real | synthetic | preset | ratio | band | in band |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['group']} | {r['statistic']} | {r['unit']} | {r['real']} | {r['synthetic']} | {r['preset']} | {r['ratio']} | "
                     f"{r['band'] or '—'} | {r['in_band'] or 'reported'} |")
    lines += ["", "Gyro rest noise on the rig is below one LSB (4.9-12.8 dps): its count sd depends on where the zero sits "
              "between two codes, so it is reported without a band. Real recordings: rig `wagyromag-rig/pitch_fast_slow_*` "
              "(leading rest until the reference leaves its median by 2 deg); gait `pyshoe-vicon/*.mat` (stance = "
              "|omega| < 0.8 rad/s smoothed over 50 ms for >= 50 ms, strides of 0.5-2.5 s, a trial is running at >= 1.15 Hz); "
              "3-D `broad/*undisturbed_{slow,fast}_rotation*` (movement samples); calib `imucal-ferraris` (the six static sections).",
              "", "The calibration rows are reported without a band: no public session was recorded with the thesis's "
              "device, and calib_thesis models that device (the thesis's 5 mg, 0.1 dps and its 22 mg LSB), not imucal's "
              "quieter unit. The foot's stance fraction counts the foot-flat samples this rule finds (heel strike and push-off "
              "rotate), not the whole contact phase."]
    if twin:
        lines += ["", "## Trajectory-driven twin (BROAD, reported)", "", "Per axis: rms of real - twin and of the real signal's "
                  "dynamic part (real - its mean), from `scripts/synth_twin.py` (results/synth/twin.md has the spectra and the filters).", "",
                  "| signal | axis | residual rms | real rms (dynamic) | ratio |", "|---|---|---|---|---|"]
        for t in twin:
            lines.append(f"| {t['signal']} | {t['axis']} | {t['residual_rms']} {t['unit']} | {t['real_rms']} {t['unit']} | {t['ratio']} |")
    with open(out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    plot(rows, out + ".png")


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 0.28 * len(rows) + 1.2))
    y = np.arange(len(rows))[::-1]
    for yi, r in zip(y, rows):
        if r["band"]:
            lo, hi = [float(x) for x in r["band"].strip("[]").split(",")]
            ax.plot([lo, hi], [yi, yi], color="0.85", lw=7, solid_capstyle="butt")
        ax.plot(float(r["ratio"]), yi, "o", color="C3" if r["in_band"] == "NO" else "C0")
    ax.axvline(1.0, color="0.4", lw=0.8)
    ax.set_xscale("log")
    ax.set_yticks(y, [f"{r['group']}: {r['statistic']}" for r in rows], fontsize=7)
    ax.set_xlabel("synthetic / real (grey: the band the test enforces)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(sl.ROOT, "results", "synth", "realism"))
    ap.add_argument("--data", default=sl.DATA)
    ap.add_argument("--imubench", default=None)
    ap.add_argument("--trials", type=int, default=12)
    ap.add_argument("--check", action="store_true", help="recompute the synthetic side, compare with the bands of OUT.csv")
    a = ap.parse_args()
    binary = sl.find_imubench(a.imubench)
    syn_v = synthetic(binary, a.trials)
    if a.check:
        real_v = {r["key"]: float(r["real"]) for r in csv.DictReader(open(a.out + ".csv"))}
        bad = [r for r in table(real_v, syn_v) if r["in_band"] == "NO"]
        for r in bad:
            print(f"synth_realism: {r['group']}: {r['statistic']}: ratio {r['ratio']} outside {r['band']} "
                  f"(real {r['real']}, synthetic {r['synthetic']})", file=sys.stderr)
        banded = sum(band is not None for _, _, _, _, band, _ in ROWS)
        print(f"synth_realism: {banded - len(bad)} of the {banded} statistics with a band are in it")
        sys.exit(1 if bad else 0)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    twin_path = os.path.join(os.path.dirname(a.out), "twin.csv")  # scripts/synth_twin.py, reported only
    twin = list(csv.DictReader(open(twin_path))) if os.path.exists(twin_path) else []
    rows = table(real(binary, a.data), syn_v)
    write(rows, a.out, twin)
    print(f"synth_realism: wrote {a.out}.{{csv,md,png}}; {sum(r['in_band'] == 'NO' for r in rows)} statistics outside their bands")


if __name__ == "__main__":
    main()
