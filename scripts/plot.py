#!/usr/bin/python3
"""Draws a synthesized signal (`imubench synth` CSV) with its labels and truth.

Panels: accelerometer, gyroscope (and magnetometer), each with the true ideal quantity dashed;
the active span shaded and the activity / pose / turn names written above; for limb_pitch the true
angle. Like the thesis's figures of synthetic signals. Matplotlib, Agg backend.

usage: scripts/plot.py FILE.csv [--out FILE.png] [--set K] [--t0 S] [--t1 S]
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        rows = list(r)
    cols = {h: i for i, h in enumerate(head)}
    num, txt = {}, {}
    for h, i in cols.items():
        vals = [row[i] for row in rows]
        try:
            num[h] = np.array([float(v) for v in vals])
        except ValueError:
            txt[h] = np.array(vals)
    return num, txt


def spans(mask):
    """[start, end) index runs where mask is true."""
    m = np.concatenate([[False], mask.astype(bool), [False]])
    d = np.diff(m.astype(int))
    return list(zip(np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]))


def runs(values):
    out, s = [], 0
    for k in range(1, len(values) + 1):
        if k == len(values) or values[k] != values[s]:
            out.append((s, k, values[s]))
            s = k
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--out", default=None)
    ap.add_argument("--set", type=int, default=0)
    ap.add_argument("--t0", type=float, default=None)
    ap.add_argument("--t1", type=float, default=None)
    a = ap.parse_args()
    num, txt = load(a.csv)
    sel = np.ones(len(num["t"]), bool)
    if "set" in num:
        sel &= num["set"] == a.set
    if a.t0 is not None:
        sel &= num["t"] >= a.t0
    if a.t1 is not None:
        sel &= num["t"] <= a.t1
    num = {k: v[sel] for k, v in num.items()}
    txt = {k: v[sel] for k, v in txt.items()}
    t = num["t"]
    counts = not np.allclose(num["acc_x"][:50], num["true_f_b_x"][:50], atol=5.0)
    panels = [("acc", "true_f_b", "specific force" + (" (counts)" if counts else " (m/s²)")),
              ("gyr", "true_omega_b", "angular rate" + (" (counts)" if counts else " (rad/s)"))]
    if "mag_x" in num:
        panels.append(("mag", "true_m_b", "magnetic field" + (" (counts)" if counts else " (µT)")))
    has_angle = "true_angle_rad" in num
    n = len(panels) + (1 if has_angle else 0)
    fig, axes = plt.subplots(n, 1, figsize=(12, 2.4 * n + 0.6), sharex=True)
    axes = np.atleast_1d(axes)
    colors = ["tab:red", "tab:green", "tab:blue"]
    active = num.get("true_active", np.zeros_like(t))
    for ax, (meas, truth, title) in zip(axes, panels):
        for c, axis in zip(colors, "xyz"):
            ax.plot(t, num[f"{meas}_{axis}"], color=c, lw=0.7, label=f"{meas}_{axis}")
            if not counts:
                ax.plot(t, num[f"{truth}_{axis}"], color=c, lw=0.8, ls="--", alpha=0.7)
        ax.set_ylabel(title)
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    if has_angle:
        ax = axes[-1]
        ax.plot(t, np.degrees(num["true_angle_rad"]), color="k", lw=0.9, label="true angle")
        if "true_intensity" in num:
            for s, e in spans(num["true_intensity"] == 1):
                ax.axvspan(t[s], t[e - 1], color="tab:orange", alpha=0.15, lw=0)
        ax.set_ylabel("angle (deg)")
        ax.legend(loc="upper right", fontsize=7)
    for ax in axes:
        for s, e in spans(active == 1):
            ax.axvspan(t[s], t[e - 1], color="0.6", alpha=0.2, lw=0)
    # Names above the top panel: the activity per run, or the calibration label.
    names = txt.get("label") if "label" in txt and np.any(txt["label"] != "") else txt.get("true_activity")
    if names is not None:
        top = axes[0]
        for s, e, name in runs(list(names)):
            if name and name != "rest" and e - s > 2:
                top.text(0.5 * (t[s] + t[e - 1]), 1.02, name, transform=top.get_xaxis_transform(), ha="center",
                         va="bottom", fontsize=7, rotation=0)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"{a.csv} (shaded: truth active)", fontsize=9)
    fig.tight_layout()
    out = a.out or a.csv.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
