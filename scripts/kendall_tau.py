#!/usr/bin/python3
"""Kendall tau between our ranking (ours_mean) and the thesis's (thesis_mean), for every synthetic
thesis table, before and after the calibrated presets.

Each table's rows with both values are ranked by them (tau-b: ties counted), with scipy. "Before"
reads the tables at a git revision (default ef25b6a, the white-noise presets), "after" the working
tree's results/thesis/. Writes OUT.csv and OUT.md (default results/synth/kendall_tau).
usage: scripts/kendall_tau.py [--before REV] [--out results/synth/kendall_tau]
"""
import argparse
import csv
import io
import os
import subprocess
import sys

from scipy.stats import kendalltau

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthlib as sl  # noqa: E402

TABLES = ["orient_synthetic_low", "orient_synthetic_high", "orient_synthetic_mixed", "detect_synthetic", "detect_synthetic_extended"]


def tau(text):
    rows = [r for r in csv.DictReader(io.StringIO(text)) if r.get("ours_mean") and r.get("thesis_mean")]
    ours = [float(r["ours_mean"]) for r in rows]
    thesis = [float(r["thesis_mean"]) for r in rows]
    res = kendalltau(ours, thesis)
    return res.statistic, res.pvalue, len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", default="ef25b6a")
    ap.add_argument("--out", default=os.path.join(sl.ROOT, "results", "synth", "kendall_tau"))
    a = ap.parse_args()
    out = []
    for t in TABLES:
        before = subprocess.run(["git", "-C", sl.ROOT, "show", f"{a.before}:results/thesis/{t}.csv"], check=True,
                                capture_output=True, text=True).stdout
        after = open(os.path.join(sl.ROOT, "results", "thesis", f"{t}.csv")).read()
        (tb, pb, nb), (ta, pa, na) = tau(before), tau(after)
        out.append({"table": t, "n_before": nb, "tau_before": f"{tb:.3f}", "p_before": f"{pb:.3g}",
                    "n_after": na, "tau_after": f"{ta:.3f}", "p_after": f"{pa:.3g}"})
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0].keys()))
        w.writeheader()
        w.writerows(out)
    lines = ["# Rankings against the thesis: Kendall tau", "",
             f"Kendall tau-b between ours_mean and thesis_mean over the rows of each synthetic thesis table that have both "
             f"(scipy.stats.kendalltau). Before: the tables at {a.before} (preset thesis_white); after: results/thesis/ now "
             "(preset thesis). `scripts/kendall_tau.py` (docs/synth.md).", "",
             "| table | rows | tau before | p | rows | tau after | p |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['table']} | {r['n_before']} | {r['tau_before']} | {r['p_before']} | {r['n_after']} | {r['tau_after']} | {r['p_after']} |"
              for r in out]
    with open(a.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
