#!/usr/bin/env python3
"""Detection figures from a detection run folder's confusion counts (docs/results-format.md: grid.csv,
counts/NNNNNN.bin, summary.csv), one pair per set:
  detect_acc_vs_window_SET.png  mean accuracy over the signals against the window W, per detector:
                                for each signal and W the best of its thresholds (the common
                                thresholds; fsd/ltsd: the grid's coarse thresholds) and of the other
                                grid parameters (hop, ...);
  detect_roc_SET.png            ROC of each detector at its TAGP cell: TPR and FPR pooled over the
                                signals at each common threshold (fsd/ltsd: the cell's grid thresholds).
The counts hold, per work item, per entry running on its cell (config order), per grid cell, a uint32
n and n x (TP, TN, FP, FN) uint32.
  plot_detection_curves.py RUN_DIR OUT_DIR SET"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MAGNITUDE = ("AMVD", "AMD", "ARED", "SHOD")
COLOURS = {"AMVD": "C0", "AMD": "C1", "ARED": "C2", "SHOD": "C3", "FRD": "C4",
           "FSD": "C0", "LTSD": "C1", "MBGTD": "C2", "MBCD": "C3"}


def params_of(text):
    out = {}
    for kv in filter(None, text.split(";")):
        k, v = kv.split("=", 1)
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = v
    return out


def read_entries(run):
    """Entries in config order: the source cells they run on (None: all) and their grid points."""
    entries = {}
    with open(os.path.join(run, "grid.csv"), newline="") as f:
        for r in csv.DictReader(f):
            e = entries.setdefault(r["label"], {"cells": {int(c) for c in r["cells"].split(";")} if r["cells"] else None, "grid": []})
            e["grid"].append(params_of(r["params"]))
    return entries


def for_each_item(run, entries, visit):
    """visit(item, label, grid_cell, counts) for every block of every item's counts file; counts is
    an n x 4 array (TP, TN, FP, FN per threshold)."""
    item_cell = {}
    with open(os.path.join(run, "trials.csv"), newline="") as f:
        for r in csv.DictReader(f):
            item_cell[int(r["item"])] = int(r["cell"])
    for item, cell in sorted(item_cell.items()):
        path = os.path.join(run, "counts", f"{item:06d}.bin")
        words = np.fromfile(path, dtype="<u4")
        pos = 0
        for label, e in entries.items():
            if e["cells"] is not None and cell not in e["cells"]:
                continue
            for g in range(len(e["grid"])):
                n = int(words[pos])
                visit(item, label, g, words[pos + 1:pos + 1 + 4 * n].reshape(n, 4).astype(np.int64))
                pos += 1 + 4 * n
        if pos != len(words):
            sys.exit(f"{path}: {len(words) - pos} words left over (grid.csv does not match the counts)")


def tagp_params(run):
    out = {}
    with open(os.path.join(run, "summary.csv"), newline="") as f:
        for r in csv.DictReader(f):
            if r["stat"] == "tagp" and r["quantity"].startswith("param:") and r["cell"] == "0":
                out.setdefault(r["label"], {})[r["quantity"][6:]] = float(r["mean"])
    return out


def style(label):
    detector = label.split("-")[0].split(" ")[0]
    dashed = "olivares2015" in label or label.endswith("SUM")
    dotted = label.endswith("PROD")
    return dict(color=COLOURS.get(detector, "k"), ls=":" if dotted else "--" if dashed else "-", label=label)


def panels(title):
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    axes[0].set_title("magnitude detectors (dashed: olivares2015 form) and FRD", fontsize=9)
    axes[1].set_title("proposals (solid ACC, dashed SUM, dotted PROD)", fontsize=9)
    fig.suptitle(title)
    return fig, axes


def panel_of(axes, label):
    return axes[0] if label.split(" ")[0] in MAGNITUDE or label.startswith("FRD") else axes[1]


def acc_vs_window(best, set_name, out):
    fig, axes = panels(f"{set_name}: mean accuracy against the window (each signal at its best threshold per window)")
    for label, per_w in best.items():
        windows = sorted(per_w)
        ys = [sum(per_w[w].values()) / len(per_w[w]) for w in windows]
        panel_of(axes, label).plot(windows, ys, marker=".", ms=3, lw=1, **style(label))
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("window W (samples)")
        ax.set_ylabel("mean accuracy")
        ax.grid(lw=0.3, which="both")
        ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def roc(pooled, set_name, out):
    fig, axes = panels(f"{set_name}: ROC at each detector's TAGP cell (pooled over the signals)")
    for label, per_g in pooled.items():
        c = np.concatenate(list(per_g.values()))
        tp, tn, fp, fn = c[:, 0], c[:, 1], c[:, 2], c[:, 3]
        ok = (tp + fn > 0) & (fp + tn > 0)
        pts = sorted(set(zip((fp[ok] / (fp[ok] + tn[ok])).tolist(), (tp[ok] / (tp[ok] + fn[ok])).tolist())))
        if not pts:
            continue
        xs, ys = [0.0] + [p[0] for p in pts] + [1.0], [0.0] + [p[1] for p in pts] + [1.0]
        area = sum((xs[i + 1] - xs[i]) * (ys[i + 1] + ys[i]) / 2 for i in range(len(xs) - 1))
        st = style(label)
        st["label"] = f"{label} (AUC {area:.3f})"
        panel_of(axes, label).plot(xs, ys, lw=1, **st)
    for ax in axes:
        ax.plot([0, 1], [0, 1], "k:", lw=0.6)
        ax.set_xlabel("FPR")
        ax.set_ylabel("TPR")
        ax.grid(lw=0.3)
        ax.legend(fontsize=6, loc="lower right", ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    run, out_dir, set_name = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out_dir, exist_ok=True)
    entries = read_entries(run)
    tagp = tagp_params(run)
    # The TAGP cell of each entry: its grid points with the TAGP's parameters but the threshold
    # (fsd/ltsd: one point per grid threshold; the others: one point, every common threshold).
    in_tagp = {}
    for label, e in entries.items():
        point = {k: v for k, v in tagp.get(label, {}).items() if k != "threshold"}
        in_tagp[label] = {g for g, p in enumerate(e["grid"]) if point and all(
            isinstance(p.get(k), float) and math.isclose(p[k], v, rel_tol=1e-9, abs_tol=1e-12) for k, v in point.items())}
    best = {}    # label -> window -> item -> best accuracy at that window
    pooled = {}  # label -> grid cell of the TAGP cell -> counts summed over the items

    def visit(item, label, g, c):
        if len(c) == 0:
            return
        w = entries[label]["grid"][g].get("window")
        if w is not None:
            acc = float(((c[:, 0] + c[:, 1]) / c.sum(axis=1)).max())
            slot = best.setdefault(label, {}).setdefault(w, {})
            slot[item] = max(slot.get(item, 0.0), acc)
        if g in in_tagp[label]:
            per_g = pooled.setdefault(label, {})
            per_g[g] = per_g[g] + c if g in per_g else c.copy()

    for_each_item(run, entries, visit)
    acc_vs_window(best, set_name, os.path.join(out_dir, f"detect_acc_vs_window_{set_name}.png"))
    roc(pooled, set_name, os.path.join(out_dir, f"detect_roc_{set_name}.png"))


if __name__ == "__main__":
    main()
