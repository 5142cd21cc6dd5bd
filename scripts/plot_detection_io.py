#!/usr/bin/python3
"""Detector input and output over time (docs/studies/detection.md#tables-and-figures, the thesis
slides' "input and output of AMVD / LTSD"): for each detector row of a detection run, one signal at
the run's TAGP — three panels on one time axis: the input magnitudes |a| (g) and |w| (deg/s), the
score with the threshold line, and the detected marker as a step over the grey-shaded reference (truth.active).
Everything is computed by the imubench binary (`synth`, `apply`); nothing is hard-coded.

usage: scripts/plot_detection_io.py RUN_DIR OUT_DIR --bin IMUBENCH [--trial K] [--labels A,B,...]
       scripts/plot_detection_io.py RUN_DIR OUT_DIR --bin IMUBENCH --dataset NAME --recording ID [--labels ...]
  RUN_DIR  a detection run (summary.csv: stat = tagp, quantity = param:NAME); synthetic by default,
           or a real-set run with --dataset/--recording (one recording read through the dataset
           adapter by `imubench apply --dataset NAME --recording ID --inputs`, which adds the input
           magnitudes and the adapter's reference marker to the detector output)
  writes OUT_DIR/detect_io_<label>_synthetic.png, or OUT_DIR/detect_io_<label>_<NAME>.png
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G0 = 9.80665
RAD2DEG = 180.0 / math.pi
# Default rows: the thesis's variant of each detector (its tables), plus FRD.
DEFAULT_LABELS = ["AMVD", "AMD", "ARED", "SHOD", "FRD-ACC", "FSD-PROD", "LTSD-SUM", "MBGTD-PROD", "MBCD-PROD"]
# On real data the thesis tabulated the |a| input of each proposal.
DEFAULT_REAL_LABELS = ["AMVD", "AMD", "ARED", "SHOD", "FRD-ACC", "FSD-ACC", "LTSD-ACC", "MBGTD-ACC", "MBCD-ACC"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def tagp_params(run_dir):
    """label -> (algorithm, {param: value}) from the run's summary.csv."""
    out = {}
    for r in read_csv(os.path.join(run_dir, "summary.csv")):
        if r["stat"] == "tagp" and r["quantity"].startswith("param:"):
            out.setdefault(r["label"], (r["algorithm"], {}))[1][r["quantity"][6:]] = float(r["mean"])
    return out


def fixed_params(run_dir, label):
    """The entry's fixed params (input, lambda, ...) from the run's resolved config, by label."""
    path = os.path.join(run_dir, "config.toml")
    try:
        import tomllib  # python >= 3.11
    except ImportError:
        return {}
    with open(path, "rb") as f:
        cfg = tomllib.load(f)
    for a in cfg.get("algorithm", []):
        if a.get("label") == label:
            return dict(a.get("params", {}))
    return {}


def source_toml(run_dir):
    try:
        import tomllib
    except ImportError:
        return None
    with open(os.path.join(run_dir, "config.toml"), "rb") as f:
        cfg = tomllib.load(f)
    return cfg.get("source", {})


def fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and v.is_integer() and abs(v) < 1e9:
        return str(int(v))
    return repr(v) if isinstance(v, float) else str(v)


def apply_cmd(binary, algo, params, out, source):
    cmd = [binary, "apply", algo] + source + ["--out", out]
    for k, v in params.items():
        cmd += ["--param", f"{k}={fmt_value(v)}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return read_csv(out)


def plot(out, label, where, params, t, acc, gyr, ref, ref_name, det, algo):
    score = [float(r["score"]) for r in det]
    active = [int(float(r["active"])) for r in det]
    th = params.get("threshold", float("nan"))
    acc_rate = sum(1 for x, y in zip(active, ref) if x == y) / len(ref)
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(10, 6.5))
    ax[0].plot(t, acc, lw=0.7, label="|a| (g)")
    ax0b = ax[0].twinx()
    ax0b.plot(t, gyr, lw=0.7, color="#dd8452", label="|w| (deg/s)")
    ax[0].set_ylabel("|a| (g)")
    ax0b.set_ylabel("|w| (deg/s)")
    ax[0].set_title(f"{label} at the TAGP of {where} ({', '.join(f'{k}={fmt_value(v)}' for k, v in params.items())}); "
                    f"accuracy {acc_rate:.3f}", fontsize=9)
    ax[1].plot(t, score, lw=0.7, color="#4c72b0")
    if th == th:
        ax[1].axhline(th, color="#c44e52", lw=1, ls="--", label=f"threshold {th:.4g}")
        ax[1].legend(loc="upper right", fontsize=8)
    dB = algo in ("fsd", "ltsd")
    if not dB and min(score) > 0:
        ax[1].set_yscale("log")
    ax[1].set_ylabel("score (dB)" if dB else "score")
    ax[2].fill_between(t, 0, ref, step="post", color="0.8", label=f"reference ({ref_name})")
    ax[2].step(t, active, where="post", color="#55a868", lw=1, label="detected (active)")
    ax[2].set_ylim(-0.1, 1.2)
    ax[2].set_ylabel("marker")
    ax[2].set_xlabel("t (s)")
    ax[2].legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--bin", required=True)
    ap.add_argument("--trial", type=int, default=0)
    ap.add_argument("--dataset", default="")
    ap.add_argument("--recording", default="")
    ap.add_argument("--labels", default="")
    a = ap.parse_args()
    if bool(a.dataset) != bool(a.recording):
        ap.error("--dataset and --recording go together")
    labels = [x for x in (a.labels or ",".join(DEFAULT_REAL_LABELS if a.dataset else DEFAULT_LABELS)).split(",") if x]
    tagp = tagp_params(a.run_dir)
    os.makedirs(a.out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        if a.dataset:
            source = ["--dataset", a.dataset, "--recording", a.recording, "--inputs"]
            where, suffix, ref_name = f"{os.path.basename(os.path.normpath(a.run_dir))}, recording {a.recording}", a.dataset, f"{a.dataset} adapter's truth.active"
            t = acc = gyr = ref = None
        else:
            src = source_toml(a.run_dir) or {"kind": "synth", "scenario": "daily_activity", "fs_hz": 40.0, "duration_s": 60.0}
            toml_path = os.path.join(tmp, "src.toml")
            with open(toml_path, "w") as f:
                f.write("[source]\n")
                for k in ("kind", "scenario", "fs_hz", "duration_s", "preset"):
                    if k in src:
                        v = src[k]
                        f.write(f'{k} = "{v}"\n' if isinstance(v, str) else f"{k} = {float(v)}\n")
            sig = os.path.join(tmp, "sig.csv")
            subprocess.run([a.bin, "synth", toml_path, "--out", sig, "--trial", str(a.trial)], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            rows = read_csv(sig)
            t = [float(r["t"]) for r in rows]
            acc = [math.sqrt(sum(float(r[f"acc_{c}"]) ** 2 for c in "xyz")) / G0 for r in rows]
            gyr = [math.sqrt(sum(float(r[f"gyr_{c}"]) ** 2 for c in "xyz")) * RAD2DEG for r in rows]
            ref = [int(float(r["true_active"])) for r in rows]
            source = [sig]
            where, suffix, ref_name = f"the synthetic run, signal {a.trial}", "synthetic", "truth.active"
        for label in labels:
            if label not in tagp:
                print(f"plot_detection_io: no TAGP for {label} in {a.run_dir}", file=sys.stderr)
                continue
            algo, params = tagp[label]
            params = {**fixed_params(a.run_dir, label), **params}
            det = apply_cmd(a.bin, algo, params, os.path.join(tmp, "det.csv"), source)
            if a.dataset:  # the input magnitudes and the reference come with the detector output
                t = [float(r["t"]) for r in det]
                acc = [float(r["acc_norm_m_s2"]) / G0 for r in det]
                gyr = [float(r["gyr_norm_rad_s"]) * RAD2DEG for r in det]
                ref = [int(float(r["active_ref"])) for r in det]
            plot(os.path.join(a.out_dir, f"detect_io_{label.lower()}_{suffix}.png"), label, where, params, t, acc, gyr, ref,
                 ref_name, det, algo)


if __name__ == "__main__":
    main()
