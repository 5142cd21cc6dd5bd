"""Helpers shared by the synthesizer scripts (fit_limb_presets.py, synth_realism.py, the sweeps and
the twin): find the imubench binary, run a config given as TOML text, read its summary, and the
Acc-Mag (projection) configs both the fit and the realism table score.
"""
import csv
import glob
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(os.path.dirname(ROOT), "shared", "data")


def find_imubench(explicit=None):
    if explicit:
        return explicit
    for c in [os.path.join(ROOT, "build", "release", "imubench")] + sorted(glob.glob(os.path.join(ROOT, "build", "*", "imubench"))):
        if os.access(c, os.X_OK):
            return c
    raise SystemExit("no imubench binary: build it (scripts/build.sh release imubench) or pass --imubench")


def run_config(binary, text, threads=2, keep=None):
    """Runs the config `text`; returns (summary rows, run folder). The folder is temporary unless `keep`."""
    tmp = tempfile.mkdtemp(prefix="imubench_")
    cfg = os.path.join(tmp, "config.toml")
    with open(cfg, "w") as f:
        f.write(text)
    out = keep or os.path.join(tmp, "run")
    env = dict(os.environ, IMUBENCH_DATA=os.environ.get("IMUBENCH_DATA", DATA))
    subprocess.run([binary, "run", cfg, "--out", out, "--threads", str(threads)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    with open(os.path.join(out, "summary.csv")) as f:
        return list(csv.DictReader(f)), out


def optimum(rows, label):
    """{cell_label: (mean, sd)} of the per-trial optimum of `label`."""
    return {r["cell_label"]: (float(r["mean"]), float(r["sd"])) for r in rows
            if r["label"] == label and r["stat"] == "optimum"}


def toml_value(v):
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(float(v)) if isinstance(v, float) else str(v)


def toml_tables(tables):
    """{"synth.limb_pitch": {"low_hz": [0.2, 0.4]}, ...} as TOML text."""
    out = []
    for name, keys in tables.items():
        out.append(f"[{name}]")
        out += [f"{k} = {toml_value(v)}" for k, v in keys.items()]
    return "\n".join(out) + "\n"


ACCMAG = '[[algorithm]]\nname = "projection"\nlabel = "Acc-Mag"\nparams = { mode = "6d"%s }\n'


def accmag_synth_config(preset, tables, trials=50, seed=5, classes=("low", "high", "mixed"), mask=""):
    """Acc-Mag on limb_pitch: one cell per intensity class (orient_synthetic's seeds by default)."""
    values = ", ".join(f'"{c}"' for c in classes)
    return (f'name = "accmag"\nstudy = "orientation"\ntrials = {trials}\nmaster_seed = {seed}\nsplit = "half"\n'
            f'[source]\nkind = "synth"\nscenario = "limb_pitch"\nfs_hz = 40.0\nduration_s = 60.0\npreset = "{preset}"\n'
            f'[[sweep]]\nkey = "synth.limb_pitch.intensity"\nvalues = [{values}]\n'
            f'[metric]\nname = "rmse_deg"\nwarmup_s = 7.5\n{mask}\n' + ACCMAG % "" + toml_tables(tables))


def accmag_rig_config(mask=""):
    """Acc-Mag on the 12 rig recordings, orient_real's preprocessing and warm-up."""
    return ('name = "accmag_rig"\nstudy = "orientation"\nsplit = "loo"\n[source]\nkind = "dataset"\n'
            f'dataset = "wagyromag_rig"\n[metric]\nname = "rmse_deg"\nwarmup_s = 7.5\nmask = "all"\n{mask}\n'
            + ACCMAG % ', convention = "rig"')


MASKS = {"whole": "", "slow": "rate_rms_below_dps = 20.0", "fast": "rate_rms_above_dps = 50.0"}
