"""The Python module against the CLI: the same samples give the same bits (python/imubench_module.cpp)."""
import csv
import json
import math
import os
import subprocess

import numpy as np
import pytest

import imubench

BIN = os.environ.get("IMUBENCH_BIN", "imubench")


def recording(path, n=2000, fs=100.0):
    """Rest, a turn about z with some tilt, rest; written as the generic CSV, returned as the parsed numbers."""
    rows = []
    for k in range(n):
        t = k / fs
        moving = 500 <= k < 1500
        w = (0.2 * math.sin(t), 0.1 * math.cos(2 * t), 0.8) if moving else (0.0, 0.0, 0.0)
        a = (0.3 * math.sin(3 * t) if moving else 0.0, 0.1, 9.79)
        m = (20.0 * math.cos(0.8 * t if moving else 0.0), 20.0 * math.sin(0.8 * t if moving else 0.0), -40.0)
        rows.append((t,) + w + a + m)
    with open(path, "w") as f:
        f.write("t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z\n")
        for r in rows:
            f.write(",".join(repr(x) for x in r) + "\n")
    x = np.array(rows)
    return x[:, 0], x[:, 1:4], x[:, 4:7], x[:, 7:10]


def cli(*args):
    return subprocess.run([BIN, *args], check=True, capture_output=True, text=True).stdout


def columns(text):
    rows = list(csv.DictReader(text.splitlines()))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_registry_lists_algorithms_with_parameter_docs():
    names = {a["name"]: a for a in imubench.algorithms()}
    assert {"madgwick", "kf", "vqf", "amvd", "shod", "ferraris1995"} <= set(names)
    beta = [p for p in names["madgwick"]["params"] if p["name"] == "beta"][0]
    assert beta["type"] == "real" and beta["doc"]
    assert all(a["family"] == "detector" for a in imubench.algorithms("detector"))


@pytest.mark.parametrize("name,params", [("madgwick", {"beta": 0.1}), ("kf", {"alpha": 100}), ("vqf", {})])
def test_filters_equal_the_cli_bit_for_bit(tmp_path, name, params):
    t, gyr, acc, mag = recording(tmp_path / "rec.csv")
    out = imubench.filter(name, t, gyr, acc, mag, **params)
    ref = columns(cli("apply", name, str(tmp_path / "rec.csv"), *[f"--param={k}={v}" for k, v in params.items()]))
    q = np.column_stack([ref["qw"], ref["qx"], ref["qy"], ref["qz"]])
    assert np.array_equal(out["q"], q)  # the CLI writes shortest round-trip numbers: exact
    if "angle_deg" in ref:
        assert np.array_equal(out["angle_deg"], ref["angle_deg"])


@pytest.mark.parametrize("name", ["amvd", "shod", "fsd"])
def test_detectors_equal_the_cli_bit_for_bit(tmp_path, name):
    t, gyr, acc, mag = recording(tmp_path / "rec.csv")
    out = imubench.detect(name, t, gyr, acc)
    ref = columns(cli("apply", name, str(tmp_path / "rec.csv")))
    assert np.array_equal(out["score"], ref["score"], equal_nan=True)
    assert np.array_equal(out["active"], ref["active"])


def test_calibrator_equals_the_cli(tmp_path):
    g = 9.80665
    poses = {"x_p": (g, 0, 0), "x_a": (-g, 0, 0), "y_p": (0, g, 0), "y_a": (0, -g, 0), "z_p": (0, 0, g), "z_a": (0, 0, -g)}
    rows, k = [], 0
    for label, a in poses.items():
        for i in range(200):
            noise = 0.01 * math.sin(7 * k + 1.3 * i)
            raw = (1.02 * a[0] + 0.01 * a[1] + 0.1 + noise, 0.98 * a[1] - 0.05 + noise, 1.01 * a[2] + 0.02 * a[0] + 0.2 - noise)
            rows.append((k / 100.0, 0.0, 0.0, 0.0) + raw + (label,))
            k += 1
    path = tmp_path / "session.csv"
    with open(path, "w") as f:
        f.write("t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,label\n")
        for r in rows:
            f.write(",".join(repr(x) if not isinstance(x, str) else x for x in r) + "\n")
    t = np.array([r[0] for r in rows])
    out = imubench.calibrate("ferraris1995", t, gyr=np.array([r[1:4] for r in rows]), acc=np.array([r[4:7] for r in rows]),
                             label=[r[7] for r in rows])
    proc = subprocess.run([BIN, "apply", "ferraris1995", str(path)], capture_output=True, text=True)
    model = json.loads(proc.stdout)
    assert out["valid"] == model["valid"] and out["status"] == model["status"]
    assert out["valid"], out["status"]
    assert np.array_equal(out["A"], np.array(model["A"]))
    assert np.array_equal(out["b"], np.array(model["b"]))


def test_score_of_a_known_error():
    n = 500
    ref = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    h = math.radians(3.0) / 2
    est = np.tile([math.cos(h), 0.0, 0.0, math.sin(h)], (n, 1))  # 3 deg about up: heading only
    s = imubench.score_orientation(est, ref)
    assert abs(s["heading_rmse_deg"] - 3.0) < 1e-9 and s["inclination_rmse_deg"] < 1e-9 and s["samples"] == n
    d = imubench.score_detection(np.array([1, 1, 0, 0]), np.array([1, 0, 0, 0]), score=np.array([0.9, 0.6, 0.2, 0.1]))
    assert d["accuracy"] == 0.75 and d["auc"] == 1.0
    assert abs(imubench.score_angle(np.array([1.0, 2.0]), np.array([0.0, 0.0])) - math.sqrt(2.5)) < 1e-12


def test_unknown_parameter_is_an_error():
    t = np.arange(10) / 100.0
    with pytest.raises(ValueError, match="unknown parameter 'bogus'"):
        imubench.filter("madgwick", t, np.zeros((10, 3)), np.tile([0, 0, 9.8], (10, 1)), bogus=1.0)
