#!/usr/bin/env python3
"""Which differences between a table's rows the thesis reports do our trials separate?

For every pair of rows that both have a thesis number, the thesis's order (A better than B) is set
against ours on the run's trials: the paired difference B − A of the per-trial optima over the
trials both rows have, its two-sided Wilcoxon signed-rank p (scipy.stats.wilcoxon) Holm-adjusted
over all the pairs, and the distance of the two rows' average ranks against Nemenyi's critical
difference (from the run's STEM_ranks.csv). Each pair is `confirmed` (our order is the thesis's at
adjusted p < 0.05), `reversed` (the opposite order at p < 0.05) or `not separated` (p ≥ 0.05; a
pair equal on every trial has no test and is left out of Holm's family, as in the tables).
The per-trial optima are read from trials.csv (the best grid cell, or the tuned value) and checked
against the table's means. docs/statistics.md#what-the-thesiss-differences-are-worth

    scripts/thesis_differences.py RUN_DIR STEM [--all]    (--all: list the confirmed pairs too)
"""
import argparse
import collections
import csv
import itertools
import math
import pathlib
import sys

import numpy as np
from scipy import stats


def per_trial_optima(run, metric, larger):
    grid, tuned = collections.defaultdict(list), {}
    with open(run / "trials.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["metric"] != metric or r["status"] != "ok":
                continue
            key, value = (r["label"], int(r["item"])), float(r["value"])
            if r["stage"] == "grid":
                grid[key].append(value)
            else:  # the continuous tuner's result, started from the best grid point
                tuned[key] = value
    opt = collections.defaultdict(dict)
    for (label, item), values in grid.items():
        opt[label][item] = max(values) if larger else min(values)
    for (label, item), v in tuned.items():
        opt[label][item] = v
    return opt


def holm(p):
    """Holm's adjustment; NaN (a pair equal on every trial: no test) is left out and gets 1."""
    tested = [i for i in np.argsort(p) if not np.isnan(p[i])]
    adj, running = np.ones(len(p)), 0.0
    for k, i in enumerate(tested):
        running = max(running, min(1.0, (len(tested) - k) * p[i]))
        adj[i] = running
    return adj


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=pathlib.Path)
    ap.add_argument("stem")
    ap.add_argument("--all", action="store_true")
    a = ap.parse_args()
    tables = a.run / "tables"
    with open(tables / f"{a.stem}.csv", newline="") as f:
        table = list(csv.DictReader(f))
    with open(tables / f"{a.stem}_ranks.csv", newline="") as f:
        rank_rows = list(csv.DictReader(f))
    ranks = {r["label"]: float(r["average_rank"]) for r in rank_rows}
    cd = float(rank_rows[0]["nemenyi_cd"])
    md = (tables / f"{a.stem}.md").read_text()
    metric = md.split("Metric: `", 1)[1].split("`", 1)[0]
    larger = "(larger is better)" in md
    first = next(iter(table[0]))
    label = lambda r: r[first] + (f"-{r['variant']}" if r.get("variant") else "")
    rows = [r for r in table if r["thesis_mean"] not in ("", "nan")]
    opt = per_trial_optima(a.run, metric, larger)
    for r in rows:
        ours = np.mean(list(opt[label(r)].values()))
        if not math.isclose(ours, float(r["ours_mean"]), rel_tol=1e-9, abs_tol=1e-12):
            sys.exit(f"{a.stem}: {label(r)}: per-trial optima average {ours}, the table says {r['ours_mean']}")
    pairs = []
    for ra, rb in itertools.combinations(rows, 2):
        ta, tb = float(ra["thesis_mean"]), float(rb["thesis_mean"])
        if ta == tb:
            continue
        la, lb = label(ra), label(rb)
        d = np.array([opt[lb][i] - opt[la][i] for i in sorted(set(opt[la]) & set(opt[lb]))])
        p = stats.wilcoxon(d).pvalue if np.any(d) else np.nan
        pairs.append((la, lb, ta, tb, d.mean(), p, abs(ranks[la] - ranks[lb])))
    adjusted = holm(np.array([q[5] for q in pairs]))
    n = len(next(iter(opt.values())))
    print(f"{a.stem}: {len(rows)} rows with a thesis number, {len(pairs)} pairs the thesis orders, "
          f"{n} trials, Nemenyi CD = {cd:.3f} ({metric}, {'larger' if larger else 'smaller'} is better)\n")
    print("| A vs B | thesis A, B | ours: mean of B − A | Wilcoxon p (Holm) | rank distance | verdict |")
    print("|---|---|---|---|---|---|")
    count = collections.Counter()
    for (la, lb, ta, tb, dm, _, dr), pa in zip(pairs, adjusted):
        thesis_b_better = (tb > ta) == larger
        ours_b_better = (dm > 0) == larger
        if pa >= 0.05:
            verdict = "not separated"
        else:
            verdict = "confirmed" if thesis_b_better == ours_b_better else "reversed"
        count[verdict] += 1
        nemenyi = "" if dr >= cd else " (< CD)"
        if a.all or verdict != "confirmed":
            print(f"| {la} vs {lb} | {ta:.4g}, {tb:.4g} | {dm:+.3g} | {pa:.2g} | {dr:.2f}{nemenyi} | {verdict} |")
    print("\n" + ", ".join(f"{k}: {count[k]}" for k in ("confirmed", "not separated", "reversed")))


if __name__ == "__main__":
    main()
