#!/usr/bin/python3
"""Calibration figures of docs/studies/calibration.md#tables-and-figures (the slides' "Señales
recogidas / calibradas"):
  F1 calib_raw_vs_calibrated.png  raw vs calibrated accelerometer of a synthetic six-position set
                                  (ferraris1995 fitted by `imubench apply`, applied by `imubench correct`);
  F2 calib_mag_magnitude.png      estimated vs true magnitude per magnetometer sample (camps2009);
  F3 calib_coverage_*.png         phi/theta histograms (80 x 100 equal-angle bins) with the empty
                                  bins marked: a good and a poor synthetic sphere, ck-tumble.
Every signal comes from running imubench (synth / apply / correct); the histograms bin those
samples as docs/studies/calibration.md#coverage-check states (centre from the linear sphere fit).
    /usr/bin/python3 scripts/plot_calibration.py BIN OUT_DIR [DATA_ROOT]
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

G = 9.80665


def run(bin_, *args):
    subprocess.run([bin_, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def col(rows, name):
    """A column by name, or by name with a unit suffix (`imubench correct` writes acc_x_m_s2)."""
    if rows and name not in rows[0]:
        match = [k for k in rows[0] if k.startswith(name + "_")]
        if len(match) != 1:
            raise KeyError(f"no column {name} (or {name}_UNIT) in {list(rows[0])}")
        name = match[0]
    return np.array([float(r[name]) if r[name] not in ("", "nan") else np.nan for r in rows])


def triad(rows, prefix):
    return np.stack([col(rows, prefix + "_" + a) for a in "xyz"], axis=1)


def synth(bin_, tmp, name, body):
    cfg = os.path.join(tmp, name + ".toml")
    with open(cfg, "w") as f:
        f.write(body)
    out = os.path.join(tmp, name + ".csv")
    run(bin_, "synth", cfg, "--out", out)
    return out


def histogram(y):
    """Empty-bin histogram of docs/studies/calibration.md#coverage-check: linear sphere-fit centre,
    80 theta x 100 phi equal-angle bins."""
    A = np.hstack([2 * y, np.ones((len(y), 1))])
    sol, *_ = np.linalg.lstsq(A, (y ** 2).sum(axis=1), rcond=None)
    v = y - sol[:3]
    phi = np.arctan2(v[:, 1], v[:, 0])
    th = np.arcsin(np.clip(v[:, 2] / np.linalg.norm(v, axis=1), -1, 1))
    row = np.minimum(79, np.floor((th + np.pi / 2) / np.pi * 80).astype(int))
    c = np.minimum(99, np.floor((phi + np.pi) / (2 * np.pi) * 100).astype(int))
    H = np.zeros((80, 100), dtype=int)
    np.add.at(H, (row, c), 1)
    return H


def plot_hist(H, title, path):
    fig, ax = plt.subplots(figsize=(7, 3.6))
    cmap = matplotlib.colormaps["viridis"].copy()
    cmap.set_bad("red")  # empty bins
    ax.imshow(np.ma.masked_equal(np.log1p(H), 0), origin="lower", extent=[-180, 180, -90, 90], aspect="auto", cmap=cmap,
              interpolation="nearest")
    ax.set_xlabel("phi (deg)")
    ax.set_ylabel("theta (deg)")
    ax.set_title(f"{title}: {int((H == 0).sum())} / 8000 bins empty (red)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main():
    bin_, out = sys.argv[1], sys.argv[2]
    data = sys.argv[3] if len(sys.argv) > 3 else os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data")
    os.makedirs(out, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        # F1: six-position set, raw vs calibrated (ferraris1995).
        six = synth(bin_, tmp, "six", '[source]\nkind = "synth"\nscenario = "calib_six_position"\npreset = "calib_thesis"\n'
                    'output_units = "si"\nfs_hz = 40.0\n[synth.calib_six_position]\nsets = 1\nhold_s = 5.0\nplacement_sd_deg = 0.5\n')
        model = os.path.join(tmp, "six.json")
        run(bin_, "apply", "ferraris1995", six, "--out", model)
        cal = os.path.join(tmp, "six_cal.csv")
        run(bin_, "correct", six, "--model", model, "--out", cal)
        raw, done = read_csv(six), read_csv(cal)
        t = col(raw, "t")
        fig, axs = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        for ax, rows, name in ((axs[0], raw, "raw (m/s^2 / g)"), (axs[1], done, "calibrated, ferraris1995 (g)")):
            a = triad(rows, "acc") / G
            for k, lab in enumerate("xyz"):
                ax.plot(t, a[:, k], lw=0.8, label=lab)
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
        axs[0].legend(ncol=3, fontsize=8)
        axs[1].set_xlabel("t (s)")
        fig.suptitle("Six-position set: raw vs calibrated accelerometer (synthetic calib_thesis device)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "calib_raw_vs_calibrated.png"), dpi=130)
        plt.close(fig)

        # F2: magnetometer sphere, estimated vs true magnitude (camps2009).
        sph = synth(bin_, tmp, "sphere", '[source]\nkind = "synth"\nscenario = "calib_sphere"\npreset = "calib_thesis"\n'
                    'output_units = "si"\nfs_hz = 8.0\n[synth.calib_sphere]\nsets = 1\nduration_s = 125.0\nlead_rest_s = 0.0\n')
        mmodel = os.path.join(tmp, "mag.json")
        run(bin_, "apply", "camps2009", sph, "--param", "sensor=mag", "--param", "ref_norm=43.2", "--out", mmodel)
        mcal = os.path.join(tmp, "sphere_cal.csv")
        run(bin_, "correct", sph, "--model", mmodel, "--out", mcal)
        raw, done = read_csv(sph), read_csv(mcal)
        true_n = np.linalg.norm(triad(raw, "true_m_b"), axis=1) / 100.0
        raw_n = np.linalg.norm(triad(raw, "mag"), axis=1) / 100.0
        est_n = np.linalg.norm(triad(done, "mag"), axis=1) / 100.0
        rms = np.sqrt(np.mean((est_n - true_n) ** 2))
        fig, ax = plt.subplots(figsize=(8, 3.6))
        ax.plot(raw_n, lw=0.7, label="raw |y|")
        ax.plot(est_n, lw=0.7, label=f"calibrated |u| (camps2009), RMS error {rms:.4f} G")
        ax.plot(true_n, lw=1.0, c="k", label="true |u|")
        ax.set_xlabel("sample")
        ax.set_ylabel("|B| (G)")
        ax.set_title("Magnetometer sphere (1000 samples): estimated vs true magnitude")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "calib_mag_magnitude.png"), dpi=130)
        plt.close(fig)

        # F3: coverage histograms of the ROC base sphere (docs/studies/calibration.md#roc-tuning:
        # 500 s at 40 Hz, 200 turns) and of the same path with four random 40-60 deg caps removed.
        dense = '[source]\nkind = "synth"\nscenario = "calib_sphere"\npreset = "calib_thesis"\noutput_units = "si"\n' \
                'fs_hz = 40.0\n[synth.calib_sphere]\nsets = 1\nduration_s = 500.0\nlead_rest_s = 0.0\nn_turns = 200\n'
        good = synth(bin_, tmp, "good", dense)
        plot_hist(histogram(triad(read_csv(good), "mag")), "synthetic sphere, 20000 samples",
                  os.path.join(out, "calib_coverage_good.png"))
        poor = synth(bin_, tmp, "poor", dense + 'random_holes = 4\nhole_half_angle_deg = [40.0, 60.0]\n')
        plot_hist(histogram(triad(read_csv(poor), "mag")), "same sphere, four 40-60 deg caps removed",
                  os.path.join(out, "calib_coverage_poor.png"))
    ck = os.path.join(data, "calibration", "ck-tumble", "acc_mag_log.csv")
    if os.path.exists(ck):
        rows = read_csv(ck)
        plot_hist(histogram(np.stack([col(rows, "m" + a) for a in "xyz"], axis=1)), "ck-tumble magnetometer, 12000 samples",
                  os.path.join(out, "calib_coverage_ck_tumble.png"))


if __name__ == "__main__":
    main()
