#!/usr/bin/python3
"""Trajectory-driven twin of a BROAD trial: the IMU its optical reference implies, beside the real one.

As IMUSim validated its simulator against real sensors (Young, Ling, Arvind, "IMUSim", IPSN 2011):
from the trial's optical reference (opt_quat, opt_pos) the angular rate (Savitzky-Golay derivative
of the attitude) and the linear acceleration (second derivative of the position) go through the
synthesizer's `replay` scenario, i.e. its environment and device stages: the earth field and
gravity measured in the trial's leading rest, a per-axis offset and a white-noise sd fitted to
that rest (preset ideal otherwise: no scale or axis errors). Then:
  - per axis, the rms of real - twin over the movement samples beside the real signal's dynamic rms,
    and the Welch spectra of both (figure);
  - the 3-D filters of orient_broad at their defaults scored on the real trial and on its twin with
    BROAD's total error (RMS over the movement samples): how far synthetic error tracks real error.
Writes OUT_DIR/twin.{csv,md}, twin_filters.csv, twin_spectra.png (default results/synth/).

usage: scripts/synth_twin.py [--trial 01_undisturbed_slow_rotation_A] [--out results/synth] [--imubench BIN]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.io import loadmat
from scipy.signal import savgol_filter, welch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthlib as sl  # noqa: E402

WINDOW = 31  # Savitzky-Golay window (samples at 285.7 Hz: 0.11 s), cubic


def qmul(a, b):
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=1)


def qconj(q):
    return q * np.array([1, -1, -1, -1])


def rotate_to_body(q, v):
    """R(q)^T v for each row: q_eb^* (0, v) q_eb."""
    p = np.concatenate([np.zeros((len(v), 1)), v], axis=1)
    return qmul(qmul(qconj(q), p), q)[:, 1:]


def fill(x):
    """Linear interpolation over NaN rows; returns the filled array and the NaN mask."""
    bad = np.isnan(x).any(axis=1)
    if bad.all():
        raise SystemExit("the trial has no optical reference")
    idx = np.arange(len(x))
    out = x.copy()
    for j in range(x.shape[1]):
        out[bad, j] = np.interp(idx[bad], idx[~bad], x[~bad, j])
    return out, bad


def trajectory(m):
    fs = float(np.asarray(m["sampling_rate"]).ravel()[0])
    q, gap = fill(np.asarray(m["opt_quat"], float))
    for k in range(1, len(q)):  # sign continuity before differentiating
        if np.dot(q[k], q[k - 1]) < 0:
            q[k] = -q[k]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    qd = savgol_filter(q, WINDOW, 3, deriv=1, delta=1 / fs, axis=0)
    w_b = 2.0 * qmul(qconj(q), qd)[:, 1:]
    pos, gap_p = fill(np.asarray(m["opt_pos"], float))
    a_e = savgol_filter(pos, WINDOW, 3, deriv=2, delta=1 / fs, axis=0)
    move = np.asarray(m["movement"]).ravel().astype(bool)
    return fs, q, w_b, a_e, move, gap | gap_p


def fit_rest(m, q, w_b, a_e, move):
    """Earth model and per-axis offsets and noise from the leading rest (before the first movement)."""
    rest = np.arange(len(move)) < max(np.argmax(move), 50)
    acc, gyr, mag = (np.asarray(m[k], float) for k in ("imu_acc", "imu_gyr", "imu_mag"))
    g = np.linalg.norm(acc[rest].mean(axis=0))
    m_e = rotate_to_body(qconj(q[rest]), mag[rest]).mean(axis=0)  # R(q) m_b
    F = np.linalg.norm(m_e)
    earth = {"gravity_m_s2": g, "mag_field_ut": F, "mag_dip_deg": np.degrees(np.arcsin(-m_e[2] / F)),
             "mag_declination_deg": np.degrees(np.arctan2(m_e[0], m_e[1]))}
    f_b = rotate_to_body(q, a_e + np.array([0, 0, g]))
    ideal = {"acc": f_b, "gyr": w_b, "mag": rotate_to_body(q, np.tile(m_e, (len(q), 1)))}
    real = {"acc": acc, "gyr": gyr, "mag": mag}
    dev = {}
    for t in ("acc", "gyr", "mag"):
        off = (real[t][rest] - ideal[t][rest]).mean(axis=0)
        sd = (real[t][rest] - ideal[t][rest] - off).std(axis=0).mean()
        dev[t] = (off, sd)
    return earth, dev, real


def twin_config(traj_csv, fs, earth, dev):
    unit = {"acc": "m_s2", "gyr": "rad_s", "mag": "ut"}
    lines = ['[source]', 'kind = "synth"', 'scenario = "replay"', 'preset = "ideal"', f'fs_hz = {fs!r}',
             '[synth.replay]', f'trajectory_csv = "{traj_csv}"', '[synth.earth]']
    lines += [f"{k} = {v!r}" for k, v in earth.items()]
    for t, (off, sd) in dev.items():
        lines += [f"[synth.sensor.{t}]", f"{t}_offset_{unit[t]} = [{off[0]!r}, {off[1]!r}, {off[2]!r}]",
                  f"{t}_noise_sd_{'mg' if t == 'acc' else unit[t]} = {sd / 9.80665e-3 if t == 'acc' else sd!r}"]
    lines += ["[synth.temperature]", "temp_rw_c_rts = 0.0", "temp_noise_c = 0.0"]
    return "\n".join(lines) + "\n"


def filters_config(kind, trial, preset_src=""):
    """orient_broad's 3-D filters at their defaults on the real trial or on the twin."""
    src = (f'[source]\nkind = "dataset"\ndataset = "broad"\nrecordings = ["{trial}"]\n' if kind == "real" else preset_src)
    algos = [("madgwick", "Madgwick", ""), ("mahony", "Mahony", ""), ("complementary", "Complementary", ""),
             ("ekf", "EKF", ""), ("ukf", "UKF", ""), ("vqf", "VQF", "")]
    body = "".join(f'[[algorithm]]\nname = "{n}"\nlabel = "{label}"\n{p}\n' for n, label, p in algos)
    return (f'name = "twin_{kind}"\nstudy = "orientation"\nsplit = "half"\n{src}'
            '[metric]\nname = "total_deg"\nmask = "active"\n' + body)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trial", default="01_undisturbed_slow_rotation_A")
    ap.add_argument("--data", default=sl.DATA)
    ap.add_argument("--out", default=os.path.join(sl.ROOT, "results", "synth"))
    ap.add_argument("--imubench", default=None)
    a = ap.parse_args()
    binary = sl.find_imubench(a.imubench)
    m = loadmat(os.path.join(a.data, "broad", a.trial + ".mat"))
    fs, q, w_b, a_e, move, gap = trajectory(m)
    earth, dev, real = fit_rest(m, q, w_b, a_e, move)
    tmp = tempfile.mkdtemp(prefix="imubench_twin_")
    traj = os.path.join(tmp, "trajectory.csv")
    t = np.arange(len(q)) / fs
    active = (move & ~gap).astype(int)
    np.savetxt(traj, np.column_stack([t, q, w_b, a_e, active]), delimiter=",", fmt="%.17g",
               header="t,qw,qx,qy,qz,wx,wy,wz,ax,ay,az,active", comments="")
    cfg_text = twin_config(traj, fs, earth, dev)
    cfg = os.path.join(tmp, "twin.toml")
    open(cfg, "w").write(cfg_text)
    out_csv = os.path.join(tmp, "twin.csv")
    subprocess.run([binary, "synth", cfg, "--out", out_csv], check=True)
    head = open(out_csv).readline().strip().split(",")
    cols = [i for i, h in enumerate(head) if h not in ("label", "true_activity")]
    arr = np.loadtxt(out_csv, delimiter=",", skiprows=1, usecols=cols)
    s = {head[i]: arr[:, j] for j, i in enumerate(cols)}
    twin = {tr: np.stack([s[f"{tr}_{x}"] for x in "xyz"], axis=1) for tr in ("acc", "gyr", "mag")}
    sel = move & ~gap
    units = {"acc": ("m/s^2", 1.0), "gyr": ("dps", np.degrees(1.0)), "mag": ("uT", 1.0)}
    rows = []
    for tr in ("gyr", "acc", "mag"):
        u, k = units[tr]
        for i, ax in enumerate("xyz"):
            res = (real[tr][sel, i] - twin[tr][sel, i]) * k
            dyn = (real[tr][sel, i] - real[tr][sel, i].mean()) * k
            rr, dr = np.sqrt(np.mean(res ** 2)), np.sqrt(np.mean(dyn ** 2))
            fr, pr = welch(real[tr][sel, i] * k, fs=fs, nperseg=1024)
            _, pt = welch(twin[tr][sel, i] * k, fs=fs, nperseg=1024)
            band = [(0, 2), (2, 10), (10, 40), (40, fs / 2)]
            ratios = [np.sqrt(pt[(fr >= lo) & (fr < hi)].sum() / pr[(fr >= lo) & (fr < hi)].sum()) for lo, hi in band]
            rows.append({"signal": tr, "axis": ax, "unit": u, "residual_rms": f"{rr:.4g}", "real_rms": f"{dr:.4g}",
                         "ratio": f"{rr / dr:.3f}", "amp_ratio_0_2hz": f"{ratios[0]:.3f}", "amp_ratio_2_10hz": f"{ratios[1]:.3f}",
                         "amp_ratio_10_40hz": f"{ratios[2]:.3f}", "amp_ratio_40hz_up": f"{ratios[3]:.3f}"})
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "twin.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    # filters on the real trial and on the twin
    real_rows, _ = sl.run_config(binary, filters_config("real", a.trial))
    twin_rows, _ = sl.run_config(binary, "trials = 1\nmaster_seed = 1\n" + filters_config("twin", a.trial, cfg_text))
    fl = []
    for label in ("Madgwick", "Mahony", "Complementary", "EKF", "UKF", "VQF"):
        rv, tv = sl.optimum(real_rows, label)[""][0], sl.optimum(twin_rows, label)[""][0]
        fl.append({"filter": label, "real_total_deg": f"{rv:.4g}", "twin_total_deg": f"{tv:.4g}", "twin_over_real": f"{tv / rv:.3f}"})
    with open(os.path.join(a.out, "twin_filters.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(fl[0].keys()))
        w.writeheader()
        w.writerows(fl)
    write_md(a, rows, fl, earth, dev, fs)
    plot(real, twin, sel, fs, os.path.join(a.out, "twin_spectra.png"), a.trial)
    print(f"synth_twin: wrote {a.out}/twin.{{csv,md}}, twin_filters.csv, twin_spectra.png")


def write_md(a, rows, fl, earth, dev, fs):
    from scipy.stats import kendalltau, spearmanr
    rv = [float(r["real_total_deg"]) for r in fl]
    tv = [float(r["twin_total_deg"]) for r in fl]
    tau = kendalltau(rv, tv).statistic
    rho = spearmanr(rv, tv).statistic
    lines = [f"# Trajectory-driven twin of BROAD trial {a.trial}", "",
             "The IMU the optical reference implies, through the synthesizer's `replay` scenario (environment and device "
             f"stages; `scripts/synth_twin.py`, docs/synth.md). Fitted to the leading rest: gravity {earth['gravity_m_s2']:.4f} m/s^2, "
             f"field {earth['mag_field_ut']:.2f} uT, dip {earth['mag_dip_deg']:.1f} deg, declination {earth['mag_declination_deg']:.1f} deg; "
             "white-noise sd gyr {:.4f} dps, acc {:.2f} mg, mag {:.3f} uT; per-axis offsets gyr [{}] dps.".format(
                 np.degrees(dev["gyr"][1]), dev["acc"][1] / 9.80665e-3, dev["mag"][1],
                 ", ".join(f"{np.degrees(x):.3f}" for x in dev["gyr"][0])), "",
             "## Residuals (movement samples)", "",
             "| signal | axis | real - twin rms | real dynamic rms | ratio | amplitude twin/real 0-2 Hz | 2-10 Hz | 10-40 Hz | > 40 Hz |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['signal']} | {r['axis']} | {r['residual_rms']} {r['unit']} | {r['real_rms']} {r['unit']} | {r['ratio']} | "
                     f"{r['amp_ratio_0_2hz']} | {r['amp_ratio_2_10hz']} | {r['amp_ratio_10_40hz']} | {r['amp_ratio_40hz_up']} |")
    lines += ["", "Amplitude ratio = sqrt of the twin's over the real signal's Welch power in the band (1024-sample segments).", "",
              "## Filters on the real trial and on its twin (defaults, BROAD total error, deg)", "",
              "| filter | real | twin | twin / real |", "|---|---|---|---|"]
    lines += [f"| {r['filter']} | {r['real_total_deg']} | {r['twin_total_deg']} | {r['twin_over_real']} |" for r in fl]
    lines += ["", f"Rank agreement of the six filters, real vs twin: Kendall tau {tau:.3f}, Spearman rho {rho:.3f}."]
    with open(os.path.join(a.out, "twin.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def plot(real, twin, sel, fs, path, trial):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 3, figsize=(10, 7.5), sharex=True)
    for r, (tr, k, u) in enumerate((("gyr", np.degrees(1.0), "dps"), ("acc", 1.0, "m/s^2"), ("mag", 1.0, "uT"))):
        for c, ax in enumerate("xyz"):
            f, pr = welch(real[tr][sel, c] * k, fs=fs, nperseg=1024)
            _, pt = welch(twin[tr][sel, c] * k, fs=fs, nperseg=1024)
            axes[r, c].loglog(f[1:], pr[1:], label="real", lw=1)
            axes[r, c].loglog(f[1:], pt[1:], label="twin", lw=1)
            axes[r, c].set_title(f"{tr}_{ax}", fontsize=9)
            if c == 0:
                axes[r, c].set_ylabel(f"PSD ({u})^2/Hz", fontsize=8)
    axes[0, 0].legend(fontsize=8)
    for c in range(3):
        axes[2, c].set_xlabel("Hz")
    fig.suptitle(f"BROAD {trial}: real IMU vs trajectory-driven twin (movement samples)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
