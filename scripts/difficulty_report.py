#!/usr/bin/python3
"""Tables and figures of a difficulty sweep: each method's score and rank against difficulty, and
where each of the thesis's conclusions holds (docs/synth.md, "Difficulty sweeps").

Reads RUN/summary.csv of experiments/configs/beyond/difficulty_{orientation,detection}.toml (one
source cell per level; the per-signal optimum). Orientation: difficulty = the level's Acc-Mag RMSE
(parameter-free), lower RMSE is better. Detection: difficulty = the level's SNR (dB), higher
accuracy is better. Writes OUT.csv, OUT.md and OUT.png.
usage: scripts/difficulty_report.py RUN OUT
"""
import argparse
import csv
import os

import numpy as np

THESIS_FIVE = ["NLMS", "MNLMS", "RLS", "HRLS", "QRDRLS"]
PROPOSALS = ["FSD-PROD", "LTSD-SUM", "MBGTD-PROD", "MBCD-PROD"]
# (claim, method, among: None = every method, test: "best" | "worst" | "top5count")
CLAIMS = {
    "orientation": [
        ("NLMS is the best of the thesis's five adaptive filters on synthetic signals (thesis, ch. 5)", "NLMS", THESIS_FIVE, "best"),
        ("NLMS is the best 1-D filter of all (ours: every 1-D filter tuned)", "NLMS", None, "best"),
        ("HRLS is the best at high intensity (thesis, real signals)", "HRLS", None, "best"),
        ("Kalman is the best at low intensity (thesis, real signals)", "Kalman", None, "best"),
        ("the dynamic Kalman beats the static one (thesis, mixed real signals)", "Kalman dynamic", ["Kalman", "Kalman dynamic"], "best"),
    ],
    "detection": [
        ("SHOD is the best detector on synthetic signals (thesis, ch. 4)", "SHOD", None, "best"),
        ("FRD is the worst (thesis)", "FRD-ACC", None, "worst"),
        ("the spectral proposals are weaker than the time-domain detectors (thesis: SNR)", "FSD-PROD",
         ["AMVD", "AMD", "ARED", "SHOD", "FSD-PROD", "LTSD-SUM"], "spectral"),
        ("the five best include four of the thesis's proposals (thesis, real signals)", None, PROPOSALS, "top5count"),
    ],
}


def level_of(label):
    return float(label.split("=")[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("out")
    a = ap.parse_args()
    rows = [r for r in csv.DictReader(open(os.path.join(a.run, "summary.csv")))
            if r["stat"] == "optimum" and r["quantity"] in ("rmse_deg", "accuracy")]
    study = "orientation" if rows[0]["quantity"] == "rmse_deg" else "detection"
    lower_better = study == "orientation"
    cells = sorted({r["cell_label"] for r in rows}, key=level_of)
    methods = list(dict.fromkeys(r["label"] for r in rows))
    score = {(r["cell_label"], r["label"]): (float(r["mean"]), float(r["sd"])) for r in rows}
    if study == "orientation":
        x = [score[(c, "Acc-Mag")][0] for c in cells]
        xlabel = "difficulty: Acc-Mag RMSE of the level (deg)"
    else:
        x = [level_of(c) for c in cells]
        xlabel = "difficulty: SNR (dB)"
    rank = {}
    for c in cells:
        order = sorted(methods, key=lambda m: score[(c, m)][0], reverse=not lower_better)
        for i, m in enumerate(order):
            rank[(c, m)] = i + 1
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["level", "difficulty", "method", "mean", "sd", "rank"])
        for c, xi in zip(cells, x):
            for m in methods:
                w.writerow([c, f"{xi:.6g}", m, f"{score[(c, m)][0]:.6g}", f"{score[(c, m)][1]:.6g}", rank[(c, m)]])
    unit = "RMSE deg" if lower_better else "accuracy"
    n = rows[0]["n"]
    lines = [f"# Difficulty sweep, {study}: {unit} (rank) per level", "",
             f"Per-signal optimum mean over {n} signals per level (rank 1 = best); run `{os.path.basename(a.run.rstrip('/'))}` of "
             f"`experiments/configs/beyond/difficulty_{study}.toml`, `scripts/difficulty_report.py`.", "",
             "| method | " + " | ".join(f"{c.split('=')[-1]} ({xi:.3g})" if lower_better else c.split("=")[-1] + " dB" for c, xi in zip(cells, x)) + " |",
             "|---|" + "---|" * len(cells)]
    if lower_better:
        lines[2] += " Column heads: the level (rms angular acceleration, deg/s^2) and its Acc-Mag RMSE (deg)."
    for m in methods:
        lines.append(f"| {m} | " + " | ".join(f"{score[(c, m)][0]:.4g} ({rank[(c, m)]})" for c in cells) + " |")
    lines += ["", "## Where the thesis's conclusions hold", "", "| conclusion | levels where it holds |", "|---|---|"]
    for claim, method, among, test in CLAIMS[study]:
        held = [c for c in cells if holds(c, method, among, test, methods, score, rank, lower_better)]
        where = ", ".join(c.split("=")[-1] for c in held) if held else "none"
        lines.append(f"| {claim} | {len(held)}/{len(cells)}: {where} |")
    with open(a.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    plot(a.out + ".png", study, cells, x, methods, score, rank, xlabel, unit)
    print(f"difficulty_report: wrote {a.out}.{{csv,md,png}}")


def holds(c, method, among, test, methods, score, rank, lower_better):
    group = among or methods
    vals = {m: score[(c, m)][0] for m in group}
    best = min(vals, key=vals.get) if lower_better else max(vals, key=vals.get)
    worst = max(vals, key=vals.get) if lower_better else min(vals, key=vals.get)
    if test == "best":
        return best == method
    if test == "worst":
        return worst == method
    if test == "spectral":  # every spectral detector below every time-domain one
        spectral, timed = ["FSD-PROD", "LTSD-SUM"], ["AMVD", "AMD", "ARED", "SHOD"]
        return max(vals[s] for s in spectral) < min(vals[t] for t in timed)
    top5 = sorted(methods, key=lambda m: rank[(c, m)])[:5]
    return sum(m in among for m in top5) >= 4


def plot(path, study, cells, x, methods, score, rank, xlabel, unit):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.8))
    for i, m in enumerate(methods):
        style = dict(marker="o", ms=3, lw=1.2, color=plt.cm.tab10(i % 10), ls="-" if i < 10 else "--")
        a1.plot(x, [score[(c, m)][0] for c in cells], label=m, **style)
        a2.plot(x, [rank[(c, m)] for c in cells], **style)
    if study == "orientation":
        for a in (a1, a2):
            a.set_xscale("log")
        a1.set_yscale("log")
    a1.set_xlabel(xlabel)
    a2.set_xlabel(xlabel)
    a1.set_ylabel(unit)
    a2.set_ylabel("rank (1 = best)")
    a2.invert_yaxis()
    a1.legend(fontsize=7, ncol=2)
    fig.suptitle(f"Difficulty sweep, {study}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
