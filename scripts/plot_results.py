#!/usr/bin/python3
"""Draws every published table (RESULTS/{thesis,real,beyond}/STEM.csv) as a bar chart: our per-trial
optimum mean ± sd beside the thesis's published number where one exists, into RESULTS/figures/; and
for every table with rank blocks (STEM_ranks.csv, written by the run) its critical-difference
diagram STEM_ranks.png (Demšar, JMLR 2006: average ranks on an axis, bars joining the rows whose
ranks differ by less than Nemenyi's CD; docs/statistics.md).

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


def cliques(ranks, cd):
    """Maximal runs of rank-sorted rows whose first and last differ by less than cd (Demšar's bars)."""
    out = []
    for i in range(len(ranks)):
        j = i
        while j + 1 < len(ranks) and ranks[j + 1] - ranks[i] < cd:
            j += 1
        if j > i and not any(a <= i and j <= b for a, b in out):
            out.append((i, j))
    return out


def bar_levels(ranks, cd):
    """Each clique's (first, last, level): bars that do not overlap share a level."""
    level_end, out = [], []
    for a, b in cliques(ranks, cd):
        n = next((i for i, e in enumerate(level_end) if e < ranks[a] - 0.3), len(level_end))
        level_end[n:n + 1] = [ranks[b]]
        out.append((a, b, n))
    return out, len(level_end)


def draw_cd_block(ax, rows, title):
    rows = sorted(rows, key=lambda r: float(r["average_rank"]))
    ranks = [float(r["average_rank"]) for r in rows]
    k, cd = int(rows[0]["methods"]), float(rows[0]["nemenyi_cd"])
    bars, levels = bar_levels(ranks, cd)
    top = 0.6 + 0.3 * levels  # the labels start below the bars
    half = (len(rows) + 1) // 2
    ax.set_xlim(0.5, k + 0.5)
    ax.set_ylim(-(top + half + 0.5), 2.2)
    ax.axis("off")
    ax.hlines(0, 1, k, color="black", lw=1)
    for t in range(1, k + 1):
        ax.vlines(t, 0, 0.15, color="black", lw=1)
        ax.text(t, 0.3, str(t), ha="center", va="bottom", fontsize=7)
    ax.hlines(1.5, 1, 1 + cd, color="black", lw=1.5)  # the CD scale bar
    ax.text(1 + cd / 2, 1.65, f"CD = {cd:.2f}", ha="center", va="bottom", fontsize=7)
    for i, (r, x) in enumerate(zip(rows, ranks)):
        left = i < half
        y = -(top + (i if left else len(rows) - 1 - i))
        end = 0.5 if left else k + 0.5
        ax.plot([x, x, end], [0, y, y], color="#333333", lw=0.8)
        ax.text(end, y, f"{r['label']} ({x:.2f})", ha="left" if left else "right", va="bottom", fontsize=6.5)
    for a, b, n in bars:
        ax.hlines(-0.4 - 0.3 * n, ranks[a] - 0.08, ranks[b] + 0.08, color="#c44e52", lw=2.5)
    p = float(rows[0]["friedman_p"])
    ax.set_title(f"{title}: Friedman p = {p:.2g} over {rows[0]['trials']} trials; bars: not distinguishable (Nemenyi, "
                 f"α = {rows[0]['alpha']})", fontsize=8)


def draw_ranks(path, out):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return False
    cells = list(dict.fromkeys(r["cell"] for r in rows))
    height = sum(0.22 * ((sum(r["cell"] == c for r in rows) + 1) // 2) + 2.0 for c in cells)
    fig, axes = plt.subplots(len(cells), 1, figsize=(8, height), squeeze=False)
    stem = os.path.basename(path)[: -len("_ranks.csv")]
    for ax, c in zip(axes[:, 0], cells):
        draw_cd_block(ax, [r for r in rows if r["cell"] == c], stem + (f" [{c}]" if c else ""))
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
            src, dst = os.path.join(d, name), os.path.join(figs, name[:-4] + ".png")
            if name.endswith("_ranks.csv"):
                n += draw_ranks(src, dst)
            elif name.endswith(".csv") and draw(src, dst):
                n += 1
    print(f"plot_results: {n} figures in {figs}")


if __name__ == "__main__":
    main()
