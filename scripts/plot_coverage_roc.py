#!/usr/bin/env python3
"""F4 (docs/studies/calibration.md#tables-and-figures): ROC curves of the coverage check, one
panel per N bucket, from a calib_coverage run's roc.csv (base, n, threshold, tpr, fpr; written by
the engine).
  plot_coverage_roc.py RUN_DIR OUT.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    run, out = sys.argv[1], sys.argv[2]
    curves = {}
    with open(f"{run}/roc.csv", newline="") as f:
        for r in csv.DictReader(f):
            curves.setdefault((int(r["n"]), r["base"]), []).append((float(r["fpr"]), float(r["tpr"])))
    ns = sorted({n for n, _ in curves})
    fig, axes = plt.subplots(1, len(ns), figsize=(4 * len(ns), 4), squeeze=False)
    for ax, n in zip(axes[0], ns):
        for (nn, base), pts in sorted(curves.items()):
            if nn != n:
                continue
            xs, ys = [0.0] + [p[0] for p in pts], [0.0] + [p[1] for p in pts]
            ax.plot(xs, ys, lw=2.5 if base == "pooled" else 1.2, label=base)
        ax.plot([0, 1], [0, 1], "k:", lw=0.8)
        ax.set_title(f"N = {n}")
        ax.set_xlabel("FPR (valid fits flagged)")
        ax.set_ylabel("TPR (invalid fits flagged)")
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Coverage check ROC: empty bins of 8000 vs fit error > 1.16 %")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
