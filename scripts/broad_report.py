#!/usr/bin/env python3
"""BROAD orientation: total / heading / inclination beside the published values, and the error per
trial group (spec-orientation §6.2, §7). Reads the orient_broad run's trials.csv (every grid point,
every trial, the three metrics), writes RES/real/broad_orientation_components.{md,csv} and
RES/figures/broad_error_per_group.png.

  /usr/bin/python3 scripts/broad_report.py RUN_DIR RES_DIR

TAGP here = the grid point with the lowest mean total over OUR 9 trials (the published TAGP is over
all 39); per-trial best = each metric's minimum over the grid, averaged over trials (as BROAD's
"minimum_value"). Published values: broad/reference/*_average_rmse.json restricted to the same trials;
VQF: the reference implementation's numbers quoted in issue 5 (defaults, 9 trials).
"""
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

METRICS = ("total_deg", "heading_deg", "inclination_deg")
JSON_KEYS = {"total_deg": "total_rmse_deg", "heading_deg": "heading_rmse_deg", "inclination_deg": "inclination_rmse_deg"}
VQF_REF = {"total_deg": 2.80, "heading_deg": 2.68, "inclination_deg": 0.64}
PUBLISHED = {"Madgwick (xio2011, float32)": "results_madgwick_average_rmse.json", "Mahony": "results_mahony_average_rmse.json"}


def data_root():
    here = Path(__file__).resolve().parent.parent
    for p in (here.parent / "shared" / "data", Path("/work/shared/data")):
        if (p / "broad").is_dir():
            return p
    return None


def load(run):
    # vals[label][grid_cell][trial][metric] = value
    vals = defaultdict(lambda: defaultdict(lambda: defaultdict(dict)))
    params = {}
    with open(Path(run) / "trials.csv") as f:
        for r in csv.DictReader(f):
            if r["status"] != "ok" or r["metric"] not in METRICS or r["stage"] != "grid":
                continue
            vals[r["label"]][r["grid_cell"]][r["recording"]][r["metric"]] = float(r["value"])
            params[(r["label"], r["grid_cell"])] = r["params"]
    return vals, params


def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs) if xs else float("nan")


def main():
    run, res = Path(sys.argv[1]), Path(sys.argv[2])
    vals, params = load(run)
    root = data_root()
    trials_info = json.load(open(root / "broad" / "trials.json"))["trials"] if root else {}
    rows = []
    tagp_per_trial = {}
    for label, cells in vals.items():
        trials = sorted({t for c in cells.values() for t in c})
        complete = {g: c for g, c in cells.items() if len(c) == len(trials)}
        g_best = min(complete, key=lambda g: mean(complete[g][t]["total_deg"] for t in trials))
        tagp = {m: mean(complete[g_best][t][m] for t in trials) for m in METRICS}
        best = {m: mean(min(c[t][m] for c in complete.values()) for t in trials) for m in METRICS}
        tagp_per_trial[label] = {t: complete[g_best][t] for t in trials}
        pub = {}
        if label in PUBLISHED and root:
            ref = json.load(open(root / "broad" / "reference" / PUBLISHED[label]))["trials"]
            pub["tagp"] = {m: mean(ref[t]["tagp_parameters"][JSON_KEYS[m]] for t in trials) for m in METRICS}
            pub["best"] = {m: mean(ref[t]["minimum_value"][JSON_KEYS[m]] for t in trials) for m in METRICS}
        elif label == "VQF (defaults)":
            pub["tagp"] = VQF_REF
        rows.append((label, params.get((label, g_best), ""), tagp, best, pub, len(trials)))

    out = res / "real"
    out.mkdir(parents=True, exist_ok=True)
    fmt = lambda x: "" if x is None else f"{x:.3f}"
    with open(out / "broad_orientation_components.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["algorithm", "tagp_params", "n_trials"] + [f"tagp_{m}" for m in METRICS] + [f"best_{m}" for m in METRICS] +
                   [f"published_tagp_{m}" for m in METRICS] + [f"published_best_{m}" for m in METRICS])
        for label, p, tagp, best, pub, n in rows:
            w.writerow([label, p, n] + [fmt(tagp[m]) for m in METRICS] + [fmt(best[m]) for m in METRICS] +
                       [fmt(pub.get("tagp", {}).get(m)) for m in METRICS] + [fmt(pub.get("best", {}).get(m)) for m in METRICS])
    md = ["# BROAD (9 trials): total / heading / inclination RMS over the movement samples (deg)", "",
          "TAGP over our 9 trials (grid point with the lowest mean total); per-trial best = each metric's grid minimum, "
          "mean over trials. Published: the benchmark's per-trial values for the same 9 trials (its TAGP is over all 39), "
          "VQF: its authors' implementation at defaults.", "",
          "| algorithm | TAGP params | TAGP total | heading | inclination | best total | heading | inclination | published total | heading | inclination |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, p, tagp, best, pub, n in rows:
        pt = pub.get("tagp", {})
        md.append(f"| {label} | {p or '—'} | " + " | ".join(fmt(tagp[m]) for m in METRICS) + " | " +
                  " | ".join(fmt(best[m]) for m in METRICS) + " | " + " | ".join(fmt(pt.get(m)) or "—" for m in METRICS) + " |")
    src = Path(__file__).resolve().parent.parent
    shown = run.resolve().relative_to(src) if run.resolve().is_relative_to(src) else run
    md += ["", f"Source: `{shown}/trials.csv` (scripts/broad_report.py). Published Madgwick/Mahony values are at the "
           "benchmark's TAGP (beta = 0.12; Kp = 0.74, Ki = 0.0012), not at our TAGP; they come from the example code's "
           "start (transposed TRIAD), ours from the first-sample TRIAD."]
    (out / "broad_orientation_components.md").write_text("\n".join(md) + "\n")

    # Figure: TAGP total error per trial group (each group's mean over its trials among our 9).
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("broad_report.py: matplotlib missing, no figure", file=sys.stderr)
        return
    groups = ["undisturbed", "rotation", "translation", "slow", "fast", "with_breaks", "disturbed", "tapping",
              "stationary_magnet", "attached_magnet"]
    labels = [l for l, *_ in rows if l in tagp_per_trial]
    present = [g for g in groups if any(g in trials_info.get(t, {}).get("groups", []) for t in tagp_per_trial[labels[0]])]
    fig, ax = plt.subplots(figsize=(11, 4.5))
    width = 0.8 / max(1, len(labels))
    for i, l in enumerate(labels):
        ys = []
        for g in present:
            ts = [t for t in tagp_per_trial[l] if g in trials_info.get(t, {}).get("groups", [])]
            ys.append(mean(tagp_per_trial[l][t]["total_deg"] for t in ts))
        ax.bar([k + i * width for k in range(len(present))], ys, width, label=l)
    ax.set_xticks([k + 0.4 - width / 2 for k in range(len(present))])
    ax.set_xticklabels(present, rotation=20, ha="right")
    ax.set_ylabel("total error RMS at TAGP (deg)")
    ax.set_yscale("log")
    ax.set_title("BROAD (our 9 trials): error per trial group")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    (res / "figures").mkdir(parents=True, exist_ok=True)
    fig.savefig(res / "figures" / "broad_error_per_group.png", dpi=120)


if __name__ == "__main__":
    main()
