#!/usr/bin/python3
"""Draws every published table (RESULTS/{thesis,real,beyond}/STEM.csv) as a bar chart: our per-trial
optimum mean ± sd beside the thesis's published number where one exists, into RESULTS/figures/.

usage: scripts/plot_results.py RESULTS_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KEYS = ("method", "detector", "variant", "algorithm", "optimizer")


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def draw(path, out):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "ours_mean" not in rows[0]:
        return False
    labels = [" ".join(r[k] for k in KEYS if r.get(k)) + (f" [{r['cell']}]" if r.get("cell") else "") for r in rows]
    ours = [num(r["ours_mean"]) for r in rows]
    sd = [num(r["ours_sd"]) for r in rows]
    thesis = [num(r.get("thesis_mean")) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 0.32 * len(rows) + 1.5))
    y = range(len(rows))
    ax.barh(list(y), ours, xerr=[0 if s != s else s for s in sd], color="#4c72b0", alpha=0.8, label="imubench (mean ± sd)")
    ty = [i for i, t in zip(y, thesis) if t == t]
    if ty:
        ax.plot([thesis[i] for i in ty], ty, "D", color="#c44e52", label="thesis")
    ax.set_yticks(list(y))
    ax.set_yticklabels(labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_title(os.path.basename(path)[:-4], fontsize=9)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(out + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(out + ".tmp.png", out)
    return True


def main():
    res = sys.argv[1]
    figs = os.path.join(res, "figures")
    os.makedirs(figs, exist_ok=True)
    n = 0
    for pub in ("thesis", "real", "beyond"):
        d = os.path.join(res, pub)
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            if name.endswith(".csv") and draw(os.path.join(d, name), os.path.join(figs, name[:-4] + ".png")):
                n += 1
    print(f"plot_results: {n} figures in {figs}")


if __name__ == "__main__":
    main()
