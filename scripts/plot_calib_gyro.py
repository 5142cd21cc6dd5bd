#!/usr/bin/env python3
"""F5: held-out turn angles before and after calibration, from a calib_gyro run's trials.csv
(docs/calibration-gyro.md): one panel per session (source cell), one box per row over the trials of
its RMS turn-angle error on the held-out turns, the uncalibrated gyro's first ("before").
  plot_calib_gyro.py RUN_DIR OUT.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BEFORE = "uncalibrated"


def main():
    run, out = sys.argv[1], sys.argv[2]
    cells, rows = [], {}  # cell -> row label (config order) -> values over trials
    with open(f"{run}/trials.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["status"].startswith("failed") or r["metric"] not in ("turn_err_deg", "turn_err_raw_deg"):
                continue
            v = float(r["value"])
            if not math.isfinite(v):
                continue
            cell = r["cell_label"] or "all"
            if cell not in cells:
                cells.append(cell)
                rows[cell] = {BEFORE: {}}
            if r["metric"] == "turn_err_raw_deg":  # the same turns for every row: one value per trial
                rows[cell][BEFORE][r["trial"]] = v
            else:
                rows[cell].setdefault(r["label"], {})[r["trial"]] = v
    fig, axes = plt.subplots(1, len(cells), figsize=(4.2 * len(cells), 5.2), squeeze=False, sharey=True)
    for ax, cell in zip(axes[0], cells):
        labels = list(rows[cell])
        ax.boxplot([list(rows[cell][k].values()) for k in labels], vert=True, widths=0.6, showfliers=True)
        ax.set_xticks(range(1, len(labels) + 1))
        ax.set_xticklabels(labels, rotation=60, ha="right", fontsize=7)
        ax.set_yscale("log")
        ax.set_title(f"{cell} ({len(rows[cell][BEFORE])} trials)")
        ax.grid(axis="y", which="both", lw=0.3)
    axes[0][0].set_ylabel("held-out turn-angle error, RMS over turns (deg)")
    fig.suptitle("Gyroscope procedures: turn angles before (uncalibrated) and after, on turns no fit used")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
