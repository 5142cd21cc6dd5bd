#!/usr/bin/env python3
"""Issue 16's campaign, scripted: bad inputs and faults against a built imubench, each outcome classified.

Every case runs the binary with a time limit (20 s) and an address-space limit (4 GiB), then puts
its outcome in one class:

  clear     it failed (exit 1 or 2) and stderr names what it must (the file and line, the key, the
            option or the folder), or it succeeded with a result that the case checks as correct
  vague     it failed, but stderr does not name that
  crash     a signal, an exit code of 128 or more, a sanitizer report, an uncaught exception
  hang      the time limit, or the memory limit (bad_alloc) was reached
  garbage   it succeeded where it must fail, or succeeded with a result the case's check refuses
  lost      a good file it must not touch (a finished run's trials.csv, a file in --out) changed

Usage: campaign.py IMUBENCH SRC_DIR [--table FILE.md] [--verbose]
Exit 1 when any case is a crash, a hang, garbage or lost data (vague is reported, not failed).
"""
import argparse
import csv
import hashlib
import math
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLASSES = ["clear", "vague", "crash", "hang", "garbage", "lost"]
TIMEOUT_S = 20
MEMORY_BYTES = 4 << 30


class Campaign:
    def __init__(self, binary, src, tmp, verbose):
        self.bin, self.src, self.tmp, self.verbose = binary, Path(src), Path(tmp), verbose
        self.counts = {}  # category -> class -> count
        self.notes = []   # lines for every case that is not clear
        self.serial = 0

    # ---- running -------------------------------------------------------------------------------

    def run(self, args, fsize=None, stdin=None, background=False):
        def limits():
            resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))
            if fsize is not None:
                signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
                resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
        cmd = [self.bin] + [str(a) for a in args]
        if background:
            return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=limits, cwd=self.tmp)
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=limits, cwd=self.tmp,
                               timeout=TIMEOUT_S, input=stdin)
            return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
        except subprocess.TimeoutExpired:
            return None, "", "timeout"

    @staticmethod
    def crashed(rc, err):
        markers = ("AddressSanitizer", "runtime error:", "terminate called", "Check failed", "Segmentation fault", "core dumped")
        return rc is not None and (rc < 0 or rc >= 128 or any(m in err for m in markers))

    def record(self, category, name, cls, detail=""):
        self.counts.setdefault(category, {c: 0 for c in CLASSES})[cls] += 1
        if cls != "clear" or self.verbose:
            self.notes.append(f"{cls:8s} {category} / {name}: {detail.strip()[:300]}")

    def expect_error(self, category, name, args, names, protect=(), **kw):
        """A case that must fail with a message containing every string of `names`."""
        before = {p: digest(p) for p in protect}
        rc, _, err = self.run(args, **kw)
        lost = [str(p) for p in protect if digest(p) != before[p]]
        if rc is None or "bad_alloc" in err:
            self.record(category, name, "hang", err)
        elif self.crashed(rc, err):
            self.record(category, name, "crash", f"exit {rc}: {err}")
        elif lost:
            self.record(category, name, "lost", "changed: " + ", ".join(lost))
        elif rc == 0:
            self.record(category, name, "garbage", "accepted")
        elif all(n in err for n in names):
            self.record(category, name, "clear")
        else:
            self.record(category, name, "vague", f"stderr lacks {names}: {err}")

    def expect_result(self, category, name, args, check, protect=(), **kw):
        """A case that must succeed; check(stdout, stderr) returns "" when the result is right."""
        before = {p: digest(p) for p in protect}
        rc, out, err = self.run(args, **kw)
        lost = [str(p) for p in protect if digest(p) != before[p]]
        if rc is None or "bad_alloc" in err:
            self.record(category, name, "hang", err)
        elif self.crashed(rc, err):
            self.record(category, name, "crash", f"exit {rc}: {err}")
        elif lost:
            self.record(category, name, "lost", "changed: " + ", ".join(lost))
        elif rc != 0:
            self.record(category, name, "vague", f"refused a valid case (exit {rc}): {err}")
        else:
            why = check(out, err)
            self.record(category, name, "garbage" if why else "clear", why)

    def error_or_result(self, category, name, args, names, check, **kw):
        """A case where a clear error and a correct result are both right answers."""
        rc, out, err = self.run(args, **kw)
        if rc == 0:
            why = check(out, err)
            self.record(category, name, "garbage" if why else "clear", why)
        elif rc is None or "bad_alloc" in err:
            self.record(category, name, "hang", err)
        elif self.crashed(rc, err):
            self.record(category, name, "crash", f"exit {rc}: {err}")
        elif any(n in err for n in names):
            self.record(category, name, "clear")
        else:
            self.record(category, name, "vague", f"stderr lacks one of {names}: {err}")

    def fresh(self, stem):
        self.serial += 1
        return self.tmp / f"{stem}_{self.serial}"

    def run_folder(self, config, *extra):
        out = self.fresh("run")
        rc, _, err = self.run(["run", config, "--out", out, "--quiet", *extra])
        if rc != 0:
            raise SystemExit(f"campaign: the good run of {config} failed: {err}")
        return out


def digest(path):
    p = Path(path)
    if p.is_symlink():
        return "link:" + os.readlink(p)
    if p.is_dir():
        return "dir:" + ",".join(sorted(f.name for f in p.iterdir()))
    if p.exists() and not p.is_file():
        return f"special:{p.stat().st_mode:o}"  # a FIFO or a device: never read
    return hashlib.sha256(p.read_bytes()).hexdigest() if p.exists() else "absent"


def sane_run(out):
    """Empty when a finished run folder is whole: every row has a status, an ok row a finite value."""
    def check(_stdout, _stderr):
        t = Path(out) / "trials.csv"
        if not t.exists() or not (Path(out) / "summary.csv").exists():
            return "no trials.csv or summary.csv"
        for k, row in enumerate(csv.DictReader(t.open()), 2):
            if row["status"] == "ok" and not math.isfinite(float(row["value"])):
                return f"trials.csv:{k}: status ok with value {row['value']}"
        return ""
    return check


# ---- config TOML ---------------------------------------------------------------------------------

# Values that no key of smoke.toml may take: each must be an error naming cfg.toml's line.
BAD_VALUES = ["nan", "inf", "-inf", "true", "1e400"]
# Values that some keys may take: a clear error or a sane run are both right.
EDGE_VALUES = ["0", "-1", "1e300", "0.5", '""', '"text"', "[]", "{}", "2147483648"]


def config_cases(c):
    cat = "config TOML"
    base = (c.src / "experiments/configs/smoke.toml").read_text()
    lines = base.splitlines()

    def write(text):
        p = c.fresh("cfg")
        p.mkdir()
        f = p / "cfg.toml"
        f.write_text(text)
        return f

    for k, line in enumerate(lines):
        if "=" not in line or line.lstrip().startswith("#"):
            continue
        key = line.split("=")[0].strip()
        for v in BAD_VALUES + EDGE_VALUES:
            text = "\n".join(lines[:k] + [f"{key} = {v}"] + lines[k + 1:]) + "\n"
            f = write(text)
            out = f.parent / "out"
            args = ["run", f, "--out", out, "--quiet"]
            if v in BAD_VALUES:
                c.expect_error(cat, f"{key} = {v}", args, ["cfg.toml:"])
            else:
                c.error_or_result(cat, f"{key} = {v}", args, ["cfg.toml:"], sane_run(out))
    grid = "grid = { alpha = { logspace = [0.0, 3.0, 7] } }"
    structural = [
        ("huge logspace", grid, "grid = { alpha = { logspace = [0, 3, 100000000] } }", ["cfg.toml:", "grid"]),
        ("range nan", grid, "grid = { alpha = { range = [1.0, nan, 1.0] } }", ["cfg.toml:", "grid"]),
        ("range inf", grid, "grid = { alpha = { range = [1.0, inf, 1.0] } }", ["cfg.toml:", "grid"]),
        ("three 3000-point axes", grid, "grid = { alpha = { linspace = [1, 2, 3000] }, beta = { linspace = [1, 2, 3000] }, "
         "gamma = { linspace = [1, 2, 3000] } }", ["cfg.toml:", "grid"]),
        ("unknown grid parameter", grid, "grid = { bogus = { logspace = [0.0, 3.0, 7] } }", ["cfg.toml:", "bogus"]),
        ("ten 10-value sweeps", "[metric]", "".join('[[sweep]]\nkey = "fs_hz"\nvalues = [10.0, 20.0, 30.0, 40.0, 50.0, '
                                                   '60.0, 70.0, 80.0, 90.0, 100.0]\n' for _ in range(10)) + "[metric]",
         ["cfg.toml:", "sweep"]),
        ("sweep of an unknown key", 'key = "synth.limb_pitch.intensity"', 'key = "synth.bogus"', ["cfg.toml:"]),
        ("sweep of a dataset key", 'key = "synth.limb_pitch.intensity"', 'key = "source.recordings"', ["cfg.toml:"]),
        ("source.bogus", 'preset = "thesis_white"', 'preset = "thesis_white"\nbogus = 1', ["cfg.toml:", "source.bogus"]),
        ("metric.bogus", 'name = "rmse_deg"', 'name = "rmse_deg"\nbogus = 1', ["cfg.toml:", "metric.bogus"]),
        ("unknown metric", 'name = "rmse_deg"', 'name = "bogus_deg"', ["cfg.toml:"]),
        ("unknown algorithm", 'name = "kf"', 'name = "bogus"', ["cfg.toml:", "bogus"]),
        ("unknown tuner", 'tuner = "anms"', 'tuner = "bogus"', ["cfg.toml:", "bogus"]),
        ("tune a parameter off the grid", 'tune = ["alpha"]', 'tune = ["bogus"]', ["cfg.toml:"]),
        ("inverted bounds", "bounds = { alpha = [0.1, 10000.0] }", "bounds = { alpha = [10000.0, 0.1] }", ["cfg.toml:"]),
        ("nan bounds", "bounds = { alpha = [0.1, 10000.0] }", "bounds = { alpha = [nan, 10000.0] }", ["cfg.toml:"]),
        ("stem ../../x", 'stem = "smoke"', 'stem = "../../x"', ["cfg.toml:", "stem"]),
        ("absolute stem", 'stem = "smoke"', 'stem = "/tmp/x"', ["cfg.toml:", "stem"]),
        ("missing table reference", 'publish = "beyond"', 'publish = "beyond"\nreference = "no_such_table"', ["reference"]),
        ("[quick] trials 0", "[quick]\ntrials = 2", "[quick]\ntrials = 0", ["quick.trials"]),
        ("[quick] unknown key", "[quick]\ntrials = 2", "[quick]\nbogus = 2", ["quick.bogus"]),
        ("unknown study", 'study = "orientation"', 'study = "bogus"', ["cfg.toml:"]),
        ("duplicate key", "trials = 4", "trials = 4\ntrials = 5", ["cfg.toml:"]),
        ("unknown top-level key", "trials = 4", "trials = 4\nbogus = 1", ["cfg.toml:", "bogus"]),
        ("no [[algorithm]]", "[[algorithm]]", "[[algorithmx]]", ["cfg.toml:"]),
        ("unterminated string", 'name = "smoke"', 'name = "smoke', ["cfg.toml:"]),
        ("unterminated table", "[metric]", "[metric", ["cfg.toml:"]),
    ]
    for name, frm, to, names in structural:
        assert frm in base, frm
        f = write(base.replace(frm, to, 1))
        c.expect_error(cat, name, ["run", f, "--out", f.parent / "out", "--quiet"], names)
    for name, text in [("empty file", ""), ("binary garbage", bytes(random.Random(1).randrange(256) for _ in range(512))),
                       ("cut in half", base[: len(base) // 2])]:
        p = c.fresh("cfg")
        p.mkdir()
        (p / "cfg.toml").write_bytes(text if isinstance(text, bytes) else text.encode())
        c.expect_error(cat, name, ["run", p / "cfg.toml", "--out", p / "out", "--quiet"], ["cfg.toml"])
    # reproducer 1: a metric with no scored sample is failed:no_samples for every tuner, never an abort
    for tuner in ["gauss_newton", "lm", "anms", "bobyqa", "nelder_mead", "subplex"]:
        f = write(base.replace("warmup_s = 7.5", "warmup_s = 100.0").replace('tuner = "anms"', f'tuner = "{tuner}"'))
        out = f.parent / "out"

        def no_samples(_o, _e, out=out):
            rows = (out / "trials.csv").read_text().splitlines()[1:]
            bad = [r for r in rows if not r.endswith(",failed:no_samples")]
            return f"{len(bad)} rows are not failed:no_samples, e.g. {bad[0]}" if bad else ""
        c.expect_result(cat, f"warmup_s = 100 with {tuner}", ["run", f, "--out", out, "--quiet"], no_samples)


# ---- run folders: --resume, two runs, --shard / --threads / merge, corruption, paths --------------

def same_bytes(a, b, files=("trials.csv", "summary.csv")):
    """A check that run folder a holds the same bytes as run folder b."""
    def check(_o, _e):
        diff = [f for f in files if digest(Path(a) / f) != digest(Path(b) / f)]
        return "differs from a one-process run: " + ", ".join(diff) if diff else ""
    return check


def resume_cases(c, smoke, det):
    cat = "--resume misuse, two runs in one folder"
    good = c.run_folder(smoke)
    protect = [good / "trials.csv", good / "config.toml", good / "manifest.json"]
    c.expect_error(cat, "--resume --trials 3", ["run", smoke, "--out", good, "--resume", "--trials", "3", "--quiet"],
                   ["4 trials, not 3"], protect)
    c.expect_error(cat, "--resume with another config", ["run", det, "--out", good, "--resume", "--quiet"],
                   ["holds a run of config 'smoke'"], protect)
    c.expect_error(cat, "--resume --quick of a full run", ["run", smoke, "--out", good, "--resume", "--quick", "--quiet"],
                   ["--quick"], protect)
    c.expect_error(cat, "--resume as another shard", ["run", smoke, "--out", good, "--resume", "--shard", "1/2", "--quiet"],
                   ["shard"], protect)
    edited = c.fresh("cfg")
    edited.mkdir()
    (edited / "smoke.toml").write_text(Path(smoke).read_text().replace("master_seed = 20141001", "master_seed = 7"))
    c.expect_error(cat, "--resume with the config edited", ["run", edited / "smoke.toml", "--out", good, "--resume", "--quiet"],
                   ["not of 'smoke'"], protect)
    c.expect_result(cat, "--resume of a finished run", ["run", smoke, "--out", good, "--resume", "--quiet"],
                    same_bytes(good, c.run_folder(smoke)))
    # two runs into one folder at once: one is refused while the other holds the lock, the other's
    # result is a one-process run's bytes
    big = c.fresh("cfg")
    big.mkdir()
    (big / "smoke.toml").write_text(Path(smoke).read_text().replace("trials = 4", "trials = 600"))
    ref = c.run_folder(big / "smoke.toml")
    for n in range(3):
        out = c.fresh("two")
        first = c.run(["run", big / "smoke.toml", "--out", out, "--quiet", "--threads", "1"], background=True)
        time.sleep(0.5)
        if first.poll() is not None:
            c.record(cat, f"a second run while the first runs ({n + 1})", "vague", "the first run ended before the second started")
            continue
        c.expect_error(cat, f"a second run while the first runs ({n + 1})", ["run", smoke, "--out", out, "--quiet"],
                       ["in use by another imubench process"])
        first.wait(timeout=120)
        why = same_bytes(out, ref)(None, None) if first.returncode == 0 else f"the first run failed: {first.stderr.read()}"
        c.record(cat, f"the first run's result ({n + 1})", "lost" if why else "clear", why)
    # a run killed (SIGKILL, SIGINT, SIGTERM) at several points, then --resume: the same bytes
    for sig, delay in [(signal.SIGKILL, 0.5), (signal.SIGKILL, 1.5), (signal.SIGINT, 1.0), (signal.SIGTERM, 1.0)]:
        out = c.fresh("killed")
        p = c.run(["run", big / "smoke.toml", "--out", out, "--quiet", "--threads", "1"], background=True)
        time.sleep(delay)
        p.send_signal(sig)
        p.wait(timeout=60)
        c.expect_result(cat, f"{signal.Signals(sig).name} after {delay} s, then --resume",
                        ["run", big / "smoke.toml", "--out", out, "--resume", "--quiet"], same_bytes(out, ref))
    # a full device while the run writes (a file size limit), then --resume
    out = c.fresh("full")
    c.expect_error(cat, "a full device (RLIMIT_FSIZE 64 KiB)", ["run", big / "smoke.toml", "--out", out, "--quiet"],
                   ["write failed"], fsize=64 << 10)
    c.expect_result(cat, "--resume after the full device", ["run", big / "smoke.toml", "--out", out, "--resume", "--quiet"],
                    same_bytes(out, ref))


def shard_cases(c, smoke, det):
    cat = "--shard / --threads / merge"
    for bad in ["/2", "1/-2", "1.5/2", "2/2/2", "0/2", "3/2", "1/", "a/b", "", "1/0"]:
        c.expect_error(cat, f"--shard '{bad}'", ["run", smoke, "--shard", bad, "--out", c.fresh("never"), "--quiet"], ["--shard"])
    for bad in ["0", "-1", "x", "1.5"]:
        c.expect_error(cat, f"--threads {bad}", ["run", smoke, "--threads", bad, "--out", c.fresh("never"), "--quiet"], ["--threads"])
    whole = c.run_folder(smoke, "--threads", "2")
    for t in ["1", "3"]:
        out = c.fresh("threads")
        c.expect_result(cat, f"--threads {t} vs 2", ["run", smoke, "--threads", t, "--out", out, "--quiet"], same_bytes(out, whole))
    a1, a2 = c.run_folder(smoke, "--shard", "1/2"), c.run_folder(smoke, "--shard", "2/2")
    b2 = c.run_folder(smoke, "--shard", "2/2", "--trials", "6")
    d1 = c.run_folder(det, "--shard", "1/2")
    three = [c.run_folder(smoke, "--shard", f"{k}/3") for k in (1, 2, 3)]
    out = c.fresh("merged")
    c.expect_result(cat, "merge 1/2 2/2", ["merge", a1, a2, "--out", out], same_bytes(out, whole))
    out = c.fresh("merged")
    c.expect_result(cat, "merge 3 shards in another order", ["merge", three[2], three[0], three[1], "--out", out], same_bytes(out, whole))
    copy = c.fresh("copy")
    shutil.copytree(a1, copy)
    for name, ins, names in [("the same shard twice", [a1, a1, a2], ["given twice"]),
                             ("a shard and its copy", [a1, copy, a2], ["is in both"]),
                             ("different trial counts", [a1, b2], ["not a shard of the run"]),
                             ("different configs", [a1, d1], ["not a shard of the run"]),
                             ("a missing shard", [a1], ["work items are missing"]),
                             ("mixed shard counts", [a1, three[1]], ["is in both"]),
                             ("a folder that is no run", [a1, c.tmp], ["run"]),
                             ("a folder that does not exist", [a1, c.tmp / "nope"], ["nope"])]:
        out = c.fresh("merged")
        c.expect_error(cat, f"merge: {name}", ["merge", *ins, "--out", out], names)
        if out.exists() or any(p.name.startswith(f".{out.name}") for p in c.tmp.iterdir()):
            c.record(cat, f"merge: {name}: output left", "garbage", f"{out} or a staging folder exists")
    c.expect_error(cat, "merge --out equal to an input", ["merge", a1, a2, "--out", a2], ["is one of the inputs"],
                   [a2 / "trials.csv", a2 / "run.json"])


def corruption_cases(c, smoke):
    cat = "corrupted run folder (report, --resume, merge)"
    ref = c.run_folder(smoke)

    def damage(how):
        r = c.run_folder(smoke)
        how(r)
        return r

    def edit(path, frm, to):
        s = path.read_text()
        assert frm in s, (path, frm)
        path.write_text(s.replace(frm, to, 1))

    item = lambda r, i: r / "items" / f"{i:06d}.csv"
    damages = [
        ("an item's cell edited", lambda r: edit(item(r, 3), "3,0,intensity=low,", "3,1,intensity=high,"), "items/000003.csv"),
        ("an item's id edited", lambda r: edit(item(r, 3), "3,0,intensity=low,", "4,0,intensity=low,"), "items/000003.csv"),
        ("an item's value edited", lambda r: edit(item(r, 2), ",ok\n", ",failed:diverged\n"), "items/000002.csv"),
        ("an item emptied", lambda r: item(r, 4).write_text(""), "items/000004.csv"),
        ("an item cut in a line", lambda r: item(r, 5).write_bytes(item(r, 5).read_bytes()[:300]), "items/000005.csv"),
        ("an item's end line removed", lambda r: item(r, 5).write_text(item(r, 5).read_text().rsplit("#", 1)[0]), "items/000005.csv"),
        ("an item of random bytes", lambda r: item(r, 6).write_bytes(os.urandom(700)), "items/000006.csv"),
        ("an item removed", lambda r: item(r, 7).unlink(), "item 7"),
        ("a counts file changed", lambda r: (r / "counts" / "000001.bin").write_bytes(b"\x01"), "counts/000001.bin"),
        ("run.json removed", lambda r: (r / "run.json").unlink(), "run.json"),
        ("run.json of random bytes", lambda r: (r / "run.json").write_bytes(os.urandom(100)), "run.json"),
        ("run.json's trials edited", lambda r: edit(r / "run.json", '"trials": 4', '"trials": 3'), "trials"),
    ]
    for name, how, names in damages:
        r = damage(how)
        c.expect_error(cat, f"report: {name}", ["report", r], [names], [r / "trials.csv", r / "summary.csv"])
        out = c.fresh("merged")
        c.expect_error(cat, f"merge: {name}", ["merge", r, "--out", out], [names], [r / "trials.csv"])
        if out.exists():
            c.record(cat, f"merge: {name}: output left", "garbage", str(out))
        if "run.json" not in name:
            c.expect_result(cat, f"--resume: {name}", ["run", smoke, "--out", r, "--resume", "--quiet"], same_bytes(r, ref))
        else:
            c.expect_error(cat, f"--resume: {name}", ["run", smoke, "--out", r, "--resume", "--quiet"], ["run.json"],
                           [r / "trials.csv"])
    for name, how in [("a row of trials.csv edited", lambda r: edit(r / "trials.csv", "\n3,0,intensity=low,", "\n3,1,intensity=low,")),
                      ("trials.csv cut", lambda r: (r / "trials.csv").write_bytes((r / "trials.csv").read_bytes()[:2000]))]:
        r = damage(how)
        c.expect_result(cat, f"report: {name} (rebuilt from the items)", ["report", r], same_bytes(r, ref))


def path_cases(c, smoke):
    cat = "--out paths"
    d = c.fresh("paths")
    (d / "real").mkdir(parents=True)
    os.symlink(d / "real", d / "link")
    (d / "file").write_text("mine")
    os.mkfifo(d / "fifo")
    (d / "foreign").mkdir()
    (d / "foreign" / "notes.txt").write_text("mine")
    cases = [("empty --out", "", ["--out"], []), ("a symlink", d / "link", ["symlink"], [d / "link", d / "real"]),
             ("a regular file", d / "file", ["not a folder"], [d / "file"]), ("a FIFO", d / "fifo", ["not a folder"], [d / "fifo"]),
             ("a folder of other files", d / "foreign", ["holds files but no imubench run"], [d / "foreign", d / "foreign" / "notes.txt"]),
             ("/dev/full", "/dev/full", ["not a folder"], []), ("a path under a file", d / "file" / "x", ["file"], [d / "file"])]
    for name, out, names, protect in cases:
        c.expect_error(cat, name, ["run", smoke, "--out", out, "--quiet"], names, protect)
    c.expect_error(cat, "report of /dev/full", ["report", "/dev/full"], ["/dev/full"])
    p = subprocess.run(f"'{c.bin}' list > /dev/full", shell=True, stderr=subprocess.PIPE, cwd=c.tmp)
    c.record(cat, "list > /dev/full", "clear" if p.returncode != 0 and p.stderr else "garbage", p.stderr.decode())


# ---- recordings and models (the input half: tests/cli/io_test.sh holds their reproducers) --------

def write_csv(path, rows, header="t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z"):
    path.write_text(header + "\n" + "".join(",".join(str(x) for x in r) + "\n" for r in rows))
    return path


def finite_output(_out, _err):
    return "" if all(x not in _out.lower() for x in ("nan", "inf")) else "non-finite values in the output"


def recording_cases(c):
    cat = "recording CSV for apply"
    d = c.fresh("csv")
    d.mkdir()
    rest = [[k / 100, 0.01, -0.02, 0.005, 0.1, 0.2, 9.8] for k in range(400)]
    good = write_csv(d / "good.csv", rest)
    c.expect_result(cat, "a good recording", ["apply", "madgwick", good], finite_output)
    for alg in ["madgwick", "kf", "shod", "vqf"]:
        for what, col, val in [("nan gyro", 2, "nan"), ("inf acc", 5, "inf"), ("-inf acc", 6, "-inf")]:
            rows = [r[:] for r in rest]
            rows[50][col] = val
            f = write_csv(d / f"{alg}_{col}.csv", rows)
            c.expect_error(cat, f"{alg}: one {what} sample", ["apply", alg, f], [f"{f.name}:52"])
    mutate = [("one sample", rest[:1], ["at least 2"]), ("no sample", [], [".csv"]),
              ("time going back", [[0.0] + rest[0][1:], [0.01] + rest[1][1:], [0.005] + rest[2][1:]] + rest[3:], [".csv:"]),
              ("a time step of 10 s", [[k * 10.0] + r[1:] for k, r in enumerate(rest)], ["--time-unit"]),
              ("deg/s read as rad/s", [[r[0], 150 * math.sin(k / 20), 0, 0] + r[4:] for k, r in enumerate(rest)], ["--gyr-unit"]),
              ("acc in g read as m/s^2", [r[:4] + [0.01, 0.02, 1.0] for r in rest], ["--acc-unit"])]
    for name, rows, names in mutate:
        alg = "ferraris1995" if "acc in g" in name else "madgwick"
        c.expect_error(cat, name, ["apply", alg, write_csv(d / "m.csv", rows)], names)
    c.expect_error(cat, "--fs 50 against a 100 Hz time column", ["apply", "madgwick", good, "--fs", "50"], ["--fs 50 Hz contradicts"])
    for f in sorted((c.src / "tests/data").glob("broken_*.csv")) + [c.src / "tests/data/empty.csv", c.src / "tests/data/header_only.csv"]:
        c.expect_error(cat, f.name, ["apply", "madgwick", f], [f.name])
    rng = random.Random(16)
    text = good.read_text()
    for k in range(20):  # random byte edits of a good file: an error naming the file, or finite output
        b = bytearray(text.encode())
        for _ in range(rng.randrange(1, 6)):
            b[rng.randrange(len(b))] = rng.choice(b"0123456789.,-+eE\n\r naNiIf\x00\xff")
        f = d / f"mut{k}.csv"
        f.write_bytes(bytes(b))
        c.error_or_result(cat, f"random edits {k}", ["apply", "madgwick", f], [f.name], finite_output)

    cat = ".mat"
    for f in sorted((c.src / "tests/data").glob("*.mat")):
        if f.name.startswith(("broken", "not_a")):
            c.expect_error(cat, f.name, ["apply", "madgwick", f], [f.name])
        else:
            c.error_or_result(cat, f.name, ["apply", "madgwick", f], [f.name], finite_output)
    src = (c.src / "tests/data/small_v5.mat").read_bytes()
    for k in range(30):  # truncations and byte edits of a v5 file
        b = bytearray(src)
        if k < 10:
            b = b[: len(b) * (k + 1) // 11]
        else:
            for _ in range(rng.randrange(1, 8)):
                b[rng.randrange(128, len(b))] = rng.randrange(256)
        f = d / f"mut{k}.mat"
        f.write_bytes(bytes(b))
        c.error_or_result(cat, f"{'cut' if k < 10 else 'edited'} v5 file {k}", ["apply", "madgwick", f], [f.name], finite_output)

    cat = "MODEL.json / correct"
    truth = write_csv(d / "truth.csv", rest)
    seed = (c.src / "tests/fuzz/seeds/model_acc.json").read_text()
    c.expect_result(cat, "a good model", ["correct", truth, "--model", c.src / "tests/fuzz/seeds/model_acc.json"], finite_output)
    for name, frm, to in [("singular A", "[[1.02, 0.01, -0.02], [0.0, 0.98, 0.015], [0.0, 0.0, 1.01]]", "[[1, 2, 3], [2, 4, 6], [0, 0, 1]]"),
                          ("nan in A", "1.02", "NaN"), ("1e400 in b", "0.2", "1e400"), ("A of 2 rows", ", [0.0, 0.0, 1.01]]", "]"),
                          ("unknown sensor", '"acc"', '"bogus"'), ("b missing", '"b"', '"bx"'), ("A a string", "[[1.02", '"x", [[1.02'),
                          ("cut in half", seed[len(seed) // 2:], ""), ("not JSON", seed, "hello")]:
        f = d / "model.json"
        f.write_text(seed.replace(frm, to, 1))
        c.expect_error(cat, name, ["correct", truth, "--model", f], ["model.json"])
    c.expect_error(cat, "a unit flag banana", ["correct", truth, "--model", c.src / "tests/fuzz/seeds/model_acc.json",
                                               "--acc-unit", "banana"], ["banana"])


CATEGORIES = ["config TOML", "recording CSV for apply", ".mat", "MODEL.json / correct", "--resume misuse, two runs in one folder",
              "--shard / --threads / merge", "corrupted run folder (report, --resume, merge)", "--out paths"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("imubench")
    ap.add_argument("src")
    ap.add_argument("--table", help="also write the table (Markdown) here")
    ap.add_argument("--verbose", action="store_true", help="list every case, not only those that are not clear")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="imubench_campaign_")
    try:
        c = Campaign(str(Path(a.imubench).resolve()), Path(a.src).resolve(), tmp, a.verbose)
        smoke, det = c.src / "experiments/configs/smoke.toml", c.src / "tests/configs/determinism.toml"
        t0 = time.time()
        config_cases(c)
        recording_cases(c)
        resume_cases(c, smoke, det)
        shard_cases(c, smoke, det)
        corruption_cases(c, smoke)
        path_cases(c, smoke)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    head = "| category | tried | " + " | ".join(CLASSES) + " |"
    rows = [head, "|---" * (len(CLASSES) + 2) + "|"]
    total = {k: 0 for k in CLASSES}
    for cat in CATEGORIES:
        n = c.counts.get(cat, {k: 0 for k in CLASSES})
        rows.append(f"| {cat} | {sum(n.values())} | " + " | ".join(str(n[k]) for k in CLASSES) + " |")
        for k in CLASSES:
            total[k] += n[k]
    rows.append(f"| **all** | {sum(total.values())} | " + " | ".join(str(total[k]) for k in CLASSES) + " |")
    print("\n".join(c.notes))
    print("\n".join(rows))
    print(f"campaign: {sum(total.values())} cases in {time.time() - t0:.0f} s")
    if a.table:
        Path(a.table).write_text("\n".join(rows) + "\n")
    bad = total["crash"] + total["hang"] + total["garbage"] + total["lost"]
    print(f"campaign: {bad} cases crashed, hung, gave garbage or lost data")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
