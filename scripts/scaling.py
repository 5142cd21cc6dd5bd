#!/usr/bin/env python3
"""How a run's wall time and memory grow (docs/performance.md#scaling): for one synthetic config per
study, the quick form's wall time against the trial count (1x, 2x, 4x) and the signal length (1x, 4x,
16x) at 2 threads, and the parallel efficiency of 2 threads against 1 (T1 / (2 T2)).

    scripts/scaling.py [--imubench build/release/imubench] [--out /tmp/imubench-scaling]

Prints a markdown table: wall time (the manifest's, start-up excluded), summed thread time, peak
resident memory (the manifest's peak_rss_mib) and each row's ratio to the study's base row. A
longer signal is the config with its duration key scaled (a copy in --out, run in this workspace).
"""
import argparse
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# (config, the [section] holding the signal's duration_s)
CASES = [("thesis/orient_synthetic.toml", "source"),
         ("thesis/detect_synthetic.toml", "source"),
         ("thesis/calib_mag.toml", "synth.calib_sphere")]


def scaled_config(src: Path, section: str, factor: int, out: Path) -> Path:
    """A copy of src whose `duration_s` in [section] is multiplied by factor."""
    text = src.read_text()
    head = re.search(r"^\[" + re.escape(section) + r"\]\s*$", text, re.M)
    if head is None:
        sys.exit(f"scaling.py: {src}: no [{section}] table")
    key = re.compile(r"^duration_s\s*=\s*([0-9.eE+-]+)", re.M).search(text, head.end())
    nxt = re.compile(r"^\[", re.M).search(text, head.end())
    if key is None or (nxt is not None and key.start() > nxt.start()):
        sys.exit(f"scaling.py: {src}: [{section}] has no duration_s")
    value = float(key.group(1)) * factor
    dst = out / f"{src.stem}_x{factor}.toml"
    dst.write_text(text[:key.start()] + f"duration_s = {value!r}" + text[key.end():])
    return dst


def run(imubench: str, config: Path, out: Path, threads: int, trials_factor: int, quick_trials: int) -> dict:
    cmd = [imubench, "run", str(config), "--quick", "--quiet", "--out", str(out), "--threads", str(threads),
           "--trials", str(quick_trials * trials_factor)]
    env = dict(os.environ, IMUBENCH_WORKSPACE=str(ROOT))
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    m = json.loads((out / "manifest.json").read_text())
    return {"wall": m["wall_time_s"], "thread": sum(m["algorithm_thread_time_s"].values()) + m["prepare_time_s"],
            "peak": m["peak_rss_mib"], "items": m["work_items"]}


def quick_trials(config: Path) -> int:
    m = re.search(r"^\[quick\][^\[]*?^trials\s*=\s*(\d+)", config.read_text(), re.M | re.S)
    if m is None:
        sys.exit(f"scaling.py: {config}: no [quick] trials")
    return int(m.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--imubench", default=str(ROOT / "build/release/imubench"))
    ap.add_argument("--out", default="/tmp/imubench-scaling")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print("| config (quick) | trials | length | threads | items | wall s | thread s | peak MiB | wall / base |")
    print("|---|---|---|---|---|---|---|---|---|")
    for rel, section in CASES:
        src = ROOT / "experiments/configs" / rel
        qt = quick_trials(src)
        rows = [(t, 1, 2) for t in (1, 2, 4)] + [(1, f, 2) for f in (4, 16)] + [(1, 1, 1)]
        base = None
        for tf, lf, th in rows:
            cfg = src if lf == 1 else scaled_config(src, section, lf, out)
            r = run(a.imubench, cfg, out / f"{src.stem}_t{tf}_l{lf}_p{th}", th, tf, qt)
            base = base or r
            print(f"| {src.stem} | {qt * tf} | {lf}x | {th} | {r['items']} | {r['wall']:.2f} | {r['thread']:.2f} | "
                  f"{r['peak']:.0f} | {r['wall'] / base['wall']:.2f} |", flush=True)
            if th == 1:
                print(f"| {src.stem}: parallel efficiency at 2 threads | | | | | "
                      f"{100 * r['wall'] / (2 * base['wall']):.0f} % | | | |", flush=True)


if __name__ == "__main__":
    main()
