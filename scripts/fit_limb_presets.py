#!/usr/bin/python3
"""Fits the limb_pitch intensity parameters of the presets `thesis` and `rig` and writes them.

The Acc-Mag (projection) filter has no parameters, so its RMSE measures the signals alone. The fit
adjusts a few synthesizer keys until Acc-Mag on 50 synthetic signals per class reaches a target:

  thesis: the thesis's synthetic tables (results/reference/thesis/orient_synthetic_{low,high}.csv,
          Acc-Mag mean within 5 % and sd within a factor 1.5), on orient_synthetic's seeds. The
          thesis printed no Acc-Mag row for mixed; its target is derived (RECONSTRUCTION): the
          fraction p of high-intensity time that makes the NLMS rows compose,
          mixed^2 = p high^2 + (1 - p) low^2, applied to the Acc-Mag rows.
          Fitted: the accelerometer's white noise (limb_pitch only: the low class's homogeneity,
          sd 1.9 % of the mean, is that of a noise-dominated error), the high class's rms angular
          acceleration (centre for the mean, relative width for the sd), and the length of the
          mixed class's high segments.
  rig:    the Wagyromag rig's 12 recordings (orient_real's Acc-Mag on the whole recordings, on the
          smooth segments (reference-rate RMS < 20 dps) and the intense ones (> 50 dps)), scored
          the same way on the synthetic mixed class with the wagyromag device. Fitted: the low and
          high classes' rms angular acceleration (centre; the high one's width) and the high
          segments' length.

Each preset file keeps its hand-written part; the block between the `fitted` markers is rewritten.
usage: scripts/fit_limb_presets.py {thesis,rig} [--imubench BIN] [--dry-run]
"""
import argparse
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthlib as sl  # noqa: E402

BEGIN, END = "# --- fitted by scripts/fit_limb_presets.py: begin", "# --- fitted: end"


def thesis_targets():
    ref = os.path.join(sl.ROOT, "results", "reference", "thesis")
    rows = {}
    for cls in ("low", "high", "mixed"):
        with open(os.path.join(ref, f"orient_synthetic_{cls}.csv")) as f:
            rows[cls] = {r["algorithm"]: (float(r["rmse_deg_mean"]), float(r["rmse_deg_sd"])) for r in csv.DictReader(f)}
    low, high = rows["low"]["Acc-Mag"], rows["high"]["Acc-Mag"]
    n_low, n_high, n_mixed = rows["low"]["NLMS"][0], rows["high"]["NLMS"][0], rows["mixed"]["NLMS"][0]
    p = (n_mixed ** 2 - n_low ** 2) / (n_high ** 2 - n_low ** 2)
    mixed = math.sqrt(p * high[0] ** 2 + (1 - p) * low[0] ** 2)
    return {"low": low, "high": high, "mixed": (mixed, None)}, p


def rig_targets(binary):
    out = {}
    for seg, mask in sl.MASKS.items():
        rows, _ = sl.run_config(binary, sl.accmag_rig_config(mask))
        out[seg] = sl.optimum(rows, "Acc-Mag")[""]
    return out


class Fit:
    """The fitted keys and how one evaluation scores them."""

    def __init__(self, kind, binary):
        self.kind, self.binary = kind, binary
        if kind == "thesis":
            self.x = {"noise_mg": 30.0, "high_acc": 1200.0, "high_w": 0.1, "high_seg": 3.0}
            self.fixed = {"low_hz": [0.2, 0.4], "low_acc_rms_dps2": [10.0, 20.0], "high_hz": [1.0, 2.5], "mixed_seg_s": [5.0, 15.0]}
        else:
            self.x = {"low_amp": 30.0, "high_acc": 900.0, "high_w": 0.1, "high_seg": 11.0}
            self.fixed = {"theta0_deg": [45.0, 65.0], "low_hz": [0.1, 0.3], "high_hz": [1.0, 2.0], "mixed_seg_s": [5.0, 15.0]}
        self.evals = 0

    def tables(self, x):
        lp = dict(self.fixed)
        w = x["high_w"]
        lp["mixed_high_seg_s"] = [round(0.5 * x["high_seg"], 3), round(1.5 * x["high_seg"], 3)]
        t = {"synth.limb_pitch": lp}
        lp["high_acc_rms_dps2"] = [round(x["high_acc"] * (1 - w), 3), round(x["high_acc"] * (1 + w), 3)]
        if self.kind == "thesis":
            t["synth.sensor.acc"] = {"acc_noise_density_mg_rthz": round(x["noise_mg"] / math.sqrt(40.0), 6)}
        else:
            lp["low_amp_deg"] = [round(0.75 * x["low_amp"], 3), round(1.25 * x["low_amp"], 3)]
        return t

    def score(self, x):
        """{target name: (mean, sd)} for x."""
        self.evals += 1
        if self.kind == "thesis":
            rows, _ = sl.run_config(self.binary, sl.accmag_synth_config("thesis", self.tables(x)))
            got = sl.optimum(rows, "Acc-Mag")
            return {c: got[f"intensity={c}"] for c in ("low", "high", "mixed")}
        out = {}
        for seg, mask in sl.MASKS.items():
            rows, _ = sl.run_config(self.binary, sl.accmag_synth_config("rig", self.tables(x), classes=("mixed",), mask=mask))
            out[seg] = sl.optimum(rows, "Acc-Mag")["intensity=mixed"]
        return out


def solve(fit, key, target_of, goal, lo, hi, tol, log=True):
    """Secant search, inside [lo, hi], of fit.x[key] for target_of(score) = goal (monotone increasing)."""
    f = lambda v: target_of(fit.score({**fit.x, key: v})) - goal  # noqa: E731
    tr = (lambda v: math.log(v)) if log else (lambda v: v)
    inv = (lambda u: math.exp(u)) if log else (lambda u: u)
    a = fit.x[key]
    fa = f(a)
    b = min(hi, max(lo, a * (1.2 if fa < 0 else 0.8) if log else a + (0.05 if fa < 0 else -0.05)))
    fb = f(b)
    for _ in range(12):
        if abs(fb) <= tol * abs(goal):
            break
        if fb == fa:
            break
        u = tr(b) - fb * (tr(b) - tr(a)) / (fb - fa)
        a, fa = b, fb
        b = min(hi, max(lo, inv(u)))
        fb = f(b)
    fit.x[key] = b
    return b


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("preset", choices=("thesis", "rig"))
    ap.add_argument("--imubench", default=None)
    ap.add_argument("--dry-run", action="store_true", help="fit and print, do not write the preset")
    a = ap.parse_args()
    binary = sl.find_imubench(a.imubench)
    fit = Fit(a.preset, binary)
    if a.preset == "thesis":
        targets, p = thesis_targets()
        print(f"targets: low {targets['low']}, high {targets['high']}, mixed {targets['mixed'][0]:.3f} (p = {p:.3f})")
        order = [("noise_mg", lambda s: s["low"][0], targets["low"][0], 1.0, 200.0, True),
                 ("high_acc", lambda s: s["high"][0], targets["high"][0], 100.0, 5000.0, True),
                 ("high_w", lambda s: s["high"][1], targets["high"][1], 0.0, 0.6, False),
                 ("high_seg", lambda s: s["mixed"][0], targets["mixed"][0], 0.5, 60.0, True)]
    else:
        targets = rig_targets(binary)
        print(f"targets (rig): {targets}")
        order = [("low_amp", lambda s: s["slow"][0], targets["slow"][0], 1.0, 80.0, True),
                 ("high_acc", lambda s: s["fast"][0], targets["fast"][0], 50.0, 5000.0, True),
                 ("high_w", lambda s: s["fast"][1], targets["fast"][1], 0.0, 0.8, False),
                 ("high_seg", lambda s: s["whole"][0], targets["whole"][0], 0.5, 60.0, True)]
    for sweep in range(3):
        for key, target_of, goal, lo, hi, log in order:
            solve(fit, key, target_of, goal, lo, hi, 0.01, log)
        got = fit.score(fit.x)
        print(f"sweep {sweep + 1}: x = {fit.x}  ->  " + ", ".join(f"{k} {m:.4g} ± {s:.3g}" for k, (m, s) in got.items()))
        names = {"thesis": ("low", "high", "mixed"), "rig": ("slow", "fast", "whole")}[a.preset]
        ok = all(abs(got[n][0] / targets[n][0] - 1) <= 0.02 for n in names)
        ok = ok and all(targets[n][1] is None or 1 / 1.3 <= got[n][1] / targets[n][1] <= 1.3 for n in names[:2])
        if ok:
            break
    print(f"{fit.evals} evaluations")
    block = [BEGIN, f"# Reached ({'orient_synthetic seeds' if a.preset == 'thesis' else 'mixed class, rig segment rules'}, "
             "50 signals; target in brackets):"]
    for n, (m, s) in got.items():
        tm, ts = targets[n]
        block.append(f"#   {n}: {m:.4g} ± {s:.3g}  [{tm:.4g}" + (f" ± {ts:.3g}]" if ts is not None else "]"))
    for table, keys in fit.tables(fit.x).items():
        name = table.replace("synth.", "")
        if name == "sensor.acc":
            name = "for_scenario.limb_pitch.sensor.acc"
        block.append(f"[{name}]")
        block += [f"{k} = {sl.toml_value(v)}" for k, v in keys.items()]
    block.append(END)
    text = "\n".join(block) + "\n"
    print(text)
    if a.dry_run:
        return
    path = os.path.join(sl.ROOT, "synth", "presets", f"{a.preset}.toml")
    old = open(path).read()
    pat = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END) + "\n", re.S)
    if not pat.search(old):
        raise SystemExit(f"{path}: no fitted block between the markers")
    with open(path, "w") as f:
        f.write(pat.sub(lambda _: text, old))
    print(f"wrote {path}; rebuild imubench (the presets are embedded)")


if __name__ == "__main__":
    main()
