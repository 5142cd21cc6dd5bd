#!/usr/bin/python3
"""Synthetic vs real statistics for the synthesizer's defaults (spec-synth §4.6).

Computes the realism targets from the recordings in ../shared/data (Wagyromag rig, BROAD) and the
same statistics of series written by `imubench synth`, and prints them side by side as a Markdown
table. RECONSTRUCTION: the thesis's generator is unknown; this table is how its replacement is
calibrated.

usage: scripts/synth_realism.py [--data DIR] [--imubench BIN] [--trials N] [--out FILE.md]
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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FS_RIG = 40.0


# ---------------------------------------------------------------- real recordings
def read_rig(path, lut):
    rows = []
    with open(path) as f:
        f.readline()
        header = f.readline().strip().rstrip(";").split(";")
        for line in f:
            parts = line.strip().rstrip(";").split(";")
            if len(parts) == len(header):
                rows.append([float(x) for x in parts])
    a = np.array(rows)
    col = {h: i for i, h in enumerate(header)}
    raw = a[:, col["Angle"]].astype(int)
    ang = np.where(raw > 0, lut[np.clip(raw, 0, len(lut) - 1)], np.nan)
    return a, col, ang


def leading_rest_rig(ang):
    """Until the reference angle leaves its initial median by 2 degrees, minus 10 samples."""
    med = np.nanmedian(ang[:20])
    out = np.nonzero(np.abs(ang - med) > 2.0)[0]
    end = (out[0] if len(out) else len(ang)) - 10
    return max(end, 0)


def window_stats(angle_deg, fs, win_s=5.0):
    """5-s windows: (rate rms dps, zero-crossing frequency Hz, half range deg)."""
    n = int(win_s * fs)
    out = []
    for s in range(0, len(angle_deg) - n + 1, n):
        w = angle_deg[s:s + n]
        if np.any(np.isnan(w)):
            continue
        rate = np.gradient(w) * fs
        x = w - w.mean()
        zc = np.count_nonzero(np.diff(np.signbit(x)))
        out.append((np.sqrt(np.mean(rate ** 2)), zc / 2.0 / win_s, 0.5 * (w.max() - w.min())))
    return np.array(out).reshape(-1, 3)


def real_stats(data):
    st = {}
    rig = os.path.join(data, "wagyromag-rig")
    lut_rows = list(csv.DictReader(open(os.path.join(rig, "angle_lut.csv"))))
    lut = np.zeros(max(int(r["raw"]) for r in lut_rows) + 1)
    for r in lut_rows:
        lut[int(r["raw"])] = float(r["angle_deg"])
    acc_sd, gyr_sd, mag_sd, dtemp, wins = [], [], [], [], []
    for p in sorted(glob.glob(os.path.join(rig, "pitch_fast_slow_*.csv"))):
        a, col, ang = read_rig(p, lut)
        end = leading_rest_rig(ang)
        if end >= 20:
            acc_sd += list(a[:end, [col["Ax"], col["Ay"], col["Az"]]].std(axis=0))
            gyr_sd += list(a[:end, [col["Gx"], col["Gy"], col["Gz"]]].std(axis=0))
            mag_sd += list(a[:end, [col["Hx"], col["Hy"], col["Hz"]]].std(axis=0))
        t = a[:, col["Temp"]]
        dtemp.append(t[-40:].mean() - t[:40].mean())
        wins.append(window_stats(ang, FS_RIG))
    w = np.vstack(wins)
    st["acc_rest_sd_counts"] = np.array(acc_sd)
    st["gyr_rest_sd_counts"] = np.array(gyr_sd)
    st["mag_rest_sd_counts"] = np.array(mag_sd)
    st["temp_rise_counts"] = np.array(dtemp)
    fast, slow = w[w[:, 0] > 60], w[w[:, 0] < 30]
    st["limb_fast_hz"], st["limb_fast_half_range_deg"], st["limb_fast_rate_rms_dps"] = fast[:, 1], fast[:, 2], fast[:, 0]
    st["limb_slow_hz"], st["limb_slow_half_range_deg"] = slow[:, 1], slow[:, 2]
    try:
        from scipy.io import loadmat
        broad = os.path.join(data, "broad")
        for speed in ("slow", "fast"):
            rms, rest = [], []
            for p in sorted(glob.glob(os.path.join(broad, f"*undisturbed_{speed}_rotation*.mat"))):
                m = loadmat(p)
                g = np.asarray(m["imu_gyr"], float)
                mv = np.asarray(m["movement"]).ravel().astype(bool)
                rms.append(np.degrees(np.sqrt(np.mean(np.sum(g[mv] ** 2, axis=1)))))
                first = np.argmax(mv) if mv.any() else len(mv)
                if first > 50:
                    rest += list(np.degrees(g[:first].std(axis=0)))
            st[f"rot3d_{speed}_rate_rms_dps"] = np.array(rms)
            if rest:
                st.setdefault("mems_gyr_rest_sd_dps", np.array([]))
                st["mems_gyr_rest_sd_dps"] = np.concatenate([st["mems_gyr_rest_sd_dps"], rest])
    except Exception as e:  # scipy missing or a file unreadable: say so, keep the rest
        print(f"synth_realism: BROAD skipped ({e})", file=sys.stderr)
    return st


# ---------------------------------------------------------------- synthetic series
def find_imubench(explicit):
    if explicit:
        return explicit
    for c in sorted(glob.glob(os.path.join(ROOT, "build", "*", "imubench"))):
        if os.access(c, os.X_OK):
            return c
    return None


def synth(binary, toml_text, trial, tmp):
    cfg = os.path.join(tmp, "cfg.toml")
    out = os.path.join(tmp, f"s{trial}.csv")
    with open(cfg, "w") as f:
        f.write(toml_text)
    subprocess.run([binary, "synth", cfg, "--out", out, "--trial", str(trial)], check=True)
    with open(out) as f:
        r = csv.reader(f)
        head = next(r)
        rows = [row for row in r]
    cols = {h: i for i, h in enumerate(head)}
    num = {}
    for h, i in cols.items():
        try:
            num[h] = np.array([float(row[i]) for row in rows])
        except ValueError:
            pass
    return num


def synth_stats(binary, trials):
    st = {}
    with tempfile.TemporaryDirectory() as tmp:
        acc, gyr, mag, dtemp = [], [], [], []
        for i in range(trials):
            s = synth(binary, '[source]\nkind = "synth"\nscenario = "limb_pitch"\npreset = "wagyromag"\n'
                      'output_units = "counts"\nduration_s = 65.0\n[synth.limb_pitch]\nintensity = "mixed"\n'
                      'lead_rest_s = 4.0\n', i, tmp)
            rest = s["true_active"] == 0
            acc += [s[f"acc_{a}"][rest].std() for a in "xyz"]
            gyr += [s[f"gyr_{a}"][rest].std() for a in "xyz"]
            mag += [s[f"mag_{a}"][rest].std() for a in "xyz"]
            tc = s["temp_c"] / 0.32
            dtemp.append(tc[-40:].mean() - tc[:40].mean())
        st["acc_rest_sd_counts"], st["gyr_rest_sd_counts"] = np.array(acc), np.array(gyr)
        st["mag_rest_sd_counts"], st["temp_rise_counts"] = np.array(mag), np.array(dtemp)
        for cls, key in (("high", "fast"), ("low", "slow")):
            ws = []
            for i in range(trials):
                s = synth(binary, '[source]\nkind = "synth"\nscenario = "limb_pitch"\npreset = "thesis_white"\n'
                          f'[synth.limb_pitch]\nintensity = "{cls}"\n', i, tmp)
                act = s["true_active"] == 1
                ws.append(window_stats(np.degrees(s["true_angle_rad"][act]), FS_RIG))
            w = np.vstack(ws)
            st[f"limb_{key}_hz"], st[f"limb_{key}_half_range_deg"] = w[:, 1], w[:, 2]
            if key == "fast":
                st["limb_fast_rate_rms_dps"] = w[:, 0]
        for speed in ("slow", "fast"):
            rms, rest = [], []
            for i in range(max(3, trials // 4)):
                s = synth(binary, '[source]\nkind = "synth"\nscenario = "random_rotation_3d"\npreset = "mems16"\n'
                          f'fs_hz = 285.714\n[synth.random_rotation_3d]\nspeed = "{speed}"\n', i, tmp)
                act = s["true_active"] == 1
                w2 = sum(s[f"true_omega_b_{a}"] ** 2 for a in "xyz")
                rms.append(np.degrees(np.sqrt(w2[act].mean())))
                rest += [np.degrees(s[f"gyr_{a}"][~act].std()) for a in "xyz"]
            st[f"rot3d_{speed}_rate_rms_dps"] = np.array(rms)
            st.setdefault("mems_gyr_rest_sd_dps", np.array([]))
            st["mems_gyr_rest_sd_dps"] = np.concatenate([st["mems_gyr_rest_sd_dps"], rest])
    return st


def fmt(x):
    if x is None or len(x) == 0:
        return "n/a"
    return f"{np.median(x):.3g} [{np.min(x):.3g}, {np.max(x):.3g}] (n={len(x)})"


ROWS = [
    ("acc_rest_sd_counts", "acc rest sd (counts/axis), rig leading rest", "wagyromag sigma_a = 7.9 mg (0.35 LSB)"),
    ("gyr_rest_sd_counts", "gyro rest sd (counts/axis)", "wagyromag sigma_g = 1 dps (sub-LSB)"),
    ("mag_rest_sd_counts", "mag rest sd (counts/axis)", "sigma_m = 0.25 uT"),
    ("temp_rise_counts", "temperature: last 1 s - first 1 s (counts)", "self-heat 10 C, tau 480 s, 0.32 C/count"),
    ("limb_fast_hz", "limb fast windows: zero-crossing frequency (Hz)", "high_hz = [0.6, 2.2]"),
    ("limb_fast_half_range_deg", "limb fast windows: half range (deg)", "high_amp_deg = [10, 30]"),
    ("limb_fast_rate_rms_dps", "limb fast windows: rate rms (dps)", ""),
    ("limb_slow_hz", "limb slow windows: zero-crossing frequency (Hz)", "low_hz = [0.05, 0.4]"),
    ("limb_slow_half_range_deg", "limb slow windows: half range (deg)", "low_amp_deg = [10, 30]"),
    ("rot3d_slow_rate_rms_dps", "3-D slow: |omega| rms over movement (dps)", "rate_rms_dps = 95"),
    ("rot3d_fast_rate_rms_dps", "3-D fast: |omega| rms over movement (dps)", "rate_rms_dps = 300"),
    ("mems_gyr_rest_sd_dps", "MEMS gyro rest sd (dps/axis), BROAD vs mems16 @285.714 Hz", "0.008 dps/sqrt(Hz)"),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared", "data"))
    ap.add_argument("--imubench", default=None, help="imubench binary (default: build/*/imubench)")
    ap.add_argument("--trials", type=int, default=12)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    real = real_stats(a.data)
    binary = find_imubench(a.imubench)
    syn = synth_stats(binary, a.trials) if binary else {}
    if not binary:
        print("synth_realism: no imubench binary found; synthetic column empty", file=sys.stderr)
    lines = ["| quantity | real: median [min, max] (n) | synthetic: median [min, max] (n) | default it sets |",
             "|---|---|---|---|"]
    for key, label, note in ROWS:
        lines.append(f"| {label} | {fmt(real.get(key))} | {fmt(syn.get(key))} | {note} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
