#!/usr/bin/env python3
"""BROAD orientation: total / heading / inclination beside the published and reference values, per
trial for the rows that have them, and the error per trial group (docs/orientation-references.md).
Reads the orient_broad run's trials.csv (every grid point, every trial, the three metrics) and
manifest.json, writes RES/real/broad_orientation_components.{md,csv},
RES/real/broad_orientation_per_trial.{md,csv} and RES/figures/broad_error_per_group.png.

  /usr/bin/python3 scripts/broad_report.py RUN_DIR RES_DIR

TAGP here = the grid point with the lowest mean total over OUR 9 trials (the published TAGP is over
all 39); per-trial best = each metric's minimum over the grid, averaged over trials (as BROAD's
"minimum_value"). Published values: broad/reference/*_average_rmse.json restricted to the same
trials, beside the rows that run the benchmark's published form. Reference values: the BROAD metric
of the authors' libraries' outputs in ../shared/reference/{vqf,fusion}/ (each README gives how they
were made), beside the rows at those libraries' defaults.
"""
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

METRICS = ("total_deg", "heading_deg", "inclination_deg")
JSON_KEYS = {"total_deg": "total_rmse_deg", "heading_deg": "heading_rmse_deg", "inclination_deg": "inclination_rmse_deg"}
PUBLISHED = {"Madgwick (BROAD published form)": "results_madgwick_average_rmse.json",
             "Mahony (BROAD published form)": "results_mahony_average_rmse.json"}
# Rows at a reference library's defaults: label -> (folder under ../shared/reference, quaternion variable).
REFERENCE = {"VQF (defaults)": ("vqf", "quat9d"), "Fusion AHRS (defaults)": ("fusion", "quat")}
# Rows shown trial by trial (with their published / reference values where they have them).
PER_TRIAL = ["Madgwick (BROAD published form)", "Mahony (BROAD published form)", "VQF (defaults)",
             "VQF (early rejection, defaults)", "VQF", "VQF (early rejection)", "Fusion AHRS (defaults)",
             "Fusion AHRS", "Fusion AHRS (rejection)"]


def data_root():
    here = Path(__file__).resolve().parent.parent
    for p in (here.parent / "shared" / "data", Path("/work/shared/data")):
        if (p / "broad").is_dir():
            return p
    return None


def fnv1a_hex(text):
    """engine/files.cpp hash_hex: 64-bit FNV-1a of the bytes, 16 hex digits."""
    h = 1469598103934665603
    for c in text.encode():
        h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def run_identity(run):
    """(run id, config hash) as every table footnote names them (engine/manifest.cpp manifest_id)."""
    try:
        m = json.load(open(Path(run) / "manifest.json"))
    except (OSError, ValueError):
        return "unknown", "unknown"
    return fnv1a_hex(m.get("config_hash", "") + m.get("git_sha", ""))[:12], m.get("config_hash", "unknown")


def qmul(a, b):
    """Hamilton product of N x 4 arrays [w x y z]."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=1)


def broad_scores(q_est, q_ref, movement):
    """The BROAD metric as algorithms/core/orientation_metrics.cpp broad_rmse (no heading alignment):
    e = q_est ⊗ q_ref⁻¹, total 2 acos|w|, heading 2 atan|z/w|, inclination 2 acos √(w² + z²), RMS
    over the movement samples whose quaternions are finite."""
    q_est = q_est / np.linalg.norm(q_est, axis=1, keepdims=True)
    q_ref = q_ref / np.linalg.norm(q_ref, axis=1, keepdims=True)
    use = (movement != 0) & np.all(np.isfinite(q_ref), axis=1) & np.all(np.isfinite(q_est), axis=1)
    e = qmul(q_est[use], q_ref[use] * np.array([1.0, -1.0, -1.0, -1.0]))
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    w, z = np.abs(e[:, 0]), e[:, 3]
    errs = {"total_deg": 2 * np.arccos(np.minimum(1.0, w)),
            "heading_deg": 2 * np.arctan(np.abs(z) / w),
            "inclination_deg": 2 * np.arccos(np.minimum(1.0, np.sqrt(w * w + z * z)))}
    return {m: float(np.degrees(np.sqrt(np.mean(v * v)))) for m, v in errs.items()}


def reference_scores(root, trials):
    """{label: {trial: {metric: value}}} for the REFERENCE rows (empty without scipy or the files)."""
    out = {}
    try:
        from scipy.io import loadmat
    except ImportError:
        print("broad_report.py: scipy missing, no reference values", file=sys.stderr)
        return out
    for label, (folder, var) in REFERENCE.items():
        ref_dir = root.parent / "reference" / folder
        if not ref_dir.is_dir():
            continue
        per = {}
        for t in trials:
            truth = loadmat(root / "broad" / f"{t}.mat", variable_names=["opt_quat", "movement"])
            ref = loadmat(ref_dir / f"{t}.mat", variable_names=[var])[var].astype(np.float64)
            per[t] = broad_scores(ref, truth["opt_quat"], truth["movement"].ravel())
        out[label] = per
    return out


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
    all_trials = sorted({t for cells in vals.values() for c in cells.values() for t in c})
    refs = reference_scores(root, all_trials) if root else {}
    published = {}  # label -> {trial: {metric: value}}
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
            published[label] = {t: {m: ref[t]["tagp_parameters"][JSON_KEYS[m]] for m in METRICS} for t in trials}
            pub["tagp"] = {m: mean(published[label][t][m] for t in trials) for m in METRICS}
            pub["best"] = {m: mean(ref[t]["minimum_value"][JSON_KEYS[m]] for t in trials) for m in METRICS}
        elif label in refs:
            published[label] = refs[label]
            pub["tagp"] = {m: mean(refs[label][t][m] for t in trials) for m in METRICS}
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
          "mean over trials. Published: the benchmark's per-trial values for the same 9 trials at its TAGP, beside the "
          "rows that run its published form. Reference: the same metric of the authors' libraries' outputs at their "
          "defaults (../shared/reference/vqf, ../shared/reference/fusion).", "",
          "| algorithm | TAGP params | TAGP total | heading | inclination | best total | heading | inclination | published / reference total | heading | inclination |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, p, tagp, best, pub, n in rows:
        pt = pub.get("tagp", {})
        md.append(f"| {label} | {p or '—'} | " + " | ".join(fmt(tagp[m]) for m in METRICS) + " | " +
                  " | ".join(fmt(best[m]) for m in METRICS) + " | " + " | ".join(fmt(pt.get(m)) or "—" for m in METRICS) + " |")
    src = Path(__file__).resolve().parent.parent
    shown = run.resolve().relative_to(src) if run.resolve().is_relative_to(src) else run
    run_id, cfg_hash = run_identity(run)
    source = (f"Source: `{shown}/trials.csv` (scripts/broad_report.py); run {run_id}, config hash {cfg_hash}.")
    md += ["", source + " Published Madgwick/Mahony values are at the benchmark's TAGP (beta = 0.12; Kp = 0.74, "
           "Ki = 0.0012) from the example code's start (transposed TRIAD), as the (BROAD published form) rows run; the "
           "other Madgwick/Mahony rows start from the first-sample TRIAD."]
    (out / "broad_orientation_components.md").write_text("\n".join(md) + "\n")

    # Per trial: the PER_TRIAL rows at their TAGP beside the published / reference values.
    with open(out / "broad_orientation_per_trial.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["algorithm", "trial"] + list(METRICS) + [f"published_{m}" for m in METRICS])
        for label in (l for l in PER_TRIAL if l in tagp_per_trial):
            for t, v in sorted(tagp_per_trial[label].items()):
                ref = published.get(label, {}).get(t, {})
                w.writerow([label, t] + [fmt(v[m]) for m in METRICS] + [fmt(ref.get(m)) for m in METRICS])
    md = ["# BROAD per trial: total / heading / inclination RMS over the movement samples (deg)", "",
          "Each row at its TAGP over our 9 trials (the fixed rows at their parameters). Published: the benchmark's "
          "per-trial values; reference: the same metric of the authors' libraries' outputs (see "
          "broad_orientation_components).", ""]
    for label in (l for l in PER_TRIAL if l in tagp_per_trial):
        md += [f"## {label}", "", "| trial | total | heading | inclination | published / reference total | heading | inclination |",
               "|---|---|---|---|---|---|---|"]
        for t, v in sorted(tagp_per_trial[label].items()):
            ref = published.get(label, {}).get(t, {})
            md.append(f"| {t} | " + " | ".join(fmt(v[m]) for m in METRICS) + " | " +
                      " | ".join(fmt(ref.get(m)) or "—" for m in METRICS) + " |")
        md.append("")
    md.append(source)
    (out / "broad_orientation_per_trial.md").write_text("\n".join(md) + "\n")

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
