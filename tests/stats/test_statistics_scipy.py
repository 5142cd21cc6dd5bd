"""The statistics of the tables (experiments/engine/statistics.hpp) against scipy.stats on fixed vectors.

Run by ctest (statistics_vs_scipy) as: python3 -m pytest tests/stats with STATS_PROBE=path/to/stats_probe.
"""
import json
import math
import os
import subprocess

import numpy as np
import pytest
from scipy import stats

PROBE = os.environ.get("STATS_PROBE", "")


def ask(requests):
    if not PROBE:
        pytest.fail("STATS_PROBE is not set (the ctest statistics_vs_scipy sets it)")
    out = subprocess.run([PROBE], input=json.dumps(requests), capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def nan(x):
    return float("nan") if x is None else x


RNG = np.random.default_rng(20240611)
# Fixed vectors: continuous (no ties), skewed, with zeros, with ties, small and large n.
NORMAL12 = RNG.normal(3.0, 1.0, 12).round(6).tolist()
SKEWED30 = RNG.lognormal(0.0, 1.0, 30).round(6).tolist()
SMALL5 = [0.31, -0.12, 0.58, 0.44, -0.05]
WITH_ZEROS = [0.0, 0.2, -0.1, 0.0, 0.35, 0.4, -0.25, 0.6, 0.15, 0.05, 0.3, 0.0]
WITH_TIES = [0.2, -0.2, 0.1, 0.3, 0.3, -0.1, 0.5, 0.2, 0.4, 0.6, 0.7, -0.3]
LARGE60 = RNG.normal(0.2, 1.0, 60).round(6).tolist()


@pytest.mark.parametrize("x", [NORMAL12, SMALL5, NORMAL12 + SMALL5 + LARGE60])
def test_wilcoxon_exact_and_large_n_equal_scipy(x):
    got = ask([{"op": "wilcoxon", "d": x}])[0]
    ref = stats.wilcoxon(x)
    assert got["exact"] == (len(x) <= 50)
    assert got["statistic"] == pytest.approx(ref.statistic, rel=1e-12)
    assert got["p"] == pytest.approx(ref.pvalue, rel=1e-9)


@pytest.mark.parametrize("x", [WITH_ZEROS, WITH_TIES])
def test_wilcoxon_with_zeros_or_ties_equals_scipy_normal_approximation(x):
    got = ask([{"op": "wilcoxon", "d": x}])[0]
    ref = stats.wilcoxon(x, method="approx")
    assert not got["exact"]
    assert got["n"] == sum(1 for v in x if v != 0)
    assert got["statistic"] == pytest.approx(ref.statistic, rel=1e-12)
    assert got["p"] == pytest.approx(ref.pvalue, rel=1e-9)


def test_wilcoxon_all_zero_differences_have_p_one():
    got = ask([{"op": "wilcoxon", "d": [0.0, 0.0, 0.0]}])[0]
    assert got["p"] == 1.0 and got["n"] == 0


def test_bca_interval_matches_scipy_within_monte_carlo_error():
    # Different random streams: the ends agree to the resampling error (~1 % of the width at 50000).
    for x in (NORMAL12, SKEWED30, SMALL5 + [1.5]):
        lo, hi = ask([{"op": "bootstrap", "x": x, "seed": 7, "resamples": 50000, "level": 0.95}])[0]
        ref = stats.bootstrap((np.array(x),), np.mean, confidence_level=0.95, n_resamples=50000, method="BCa",
                              random_state=np.random.default_rng(1)).confidence_interval
        width = ref.high - ref.low
        assert abs(lo - ref.low) < 0.03 * width, (x, lo, ref.low)
        assert abs(hi - ref.high) < 0.03 * width, (x, hi, ref.high)
        assert lo < np.mean(x) < hi


def test_bootstrap_is_a_function_of_the_seed():
    a, b, c = ask([{"op": "bootstrap", "x": SKEWED30, "seed": s, "resamples": 2000, "level": 0.95} for s in (3, 3, 4)])
    assert a == b and a != c


@pytest.mark.parametrize("x", [NORMAL12, WITH_TIES, [2.0, 2.0, 1.0, 3.0, 2.0]])
def test_ranks_and_quantiles_equal_scipy_and_numpy(x):
    ranks, (med, q1, q3) = ask([{"op": "ranks", "x": x}, {"op": "median_iqr", "x": x}])
    assert ranks == pytest.approx(stats.rankdata(x).tolist(), rel=0, abs=0)
    assert [med, q1, q3] == pytest.approx(np.percentile(x, [50, 25, 75]).tolist(), rel=1e-14)


def test_friedman_equals_scipy_with_and_without_ties():
    blocks = RNG.normal(0.0, 1.0, (8, 4))
    blocks[:, 2] += 1.0
    tied = [[1.0, 2.0, 2.0, 3.0], [1.0, 1.0, 2.0, 2.0], [3.0, 1.0, 2.0, 2.0], [1.0, 3.0, 3.0, 2.0], [2.0, 1.0, 3.0, 4.0]]
    for values in (blocks.round(6).tolist(), tied):
        for larger in (False, True):
            got = ask([{"op": "friedman", "values": values, "larger_is_better": larger}])[0]
            v = -np.array(values) if larger else np.array(values)
            ref = stats.friedmanchisquare(*v.T)
            assert got["chi2"] == pytest.approx(ref.statistic, rel=1e-12)
            assert got["p"] == pytest.approx(ref.pvalue, rel=1e-9)
            assert got["average_rank"] == pytest.approx(stats.rankdata(v, axis=1).mean(axis=0).tolist(), rel=1e-14)
            k, n = v.shape[1], v.shape[0]
            q = stats.studentized_range.ppf(0.95, k, np.inf) / math.sqrt(2)
            assert got["q_alpha"] == pytest.approx(q, rel=1e-6)
            assert got["cd"] == pytest.approx(q * math.sqrt(k * (k + 1) / (6 * n)), rel=1e-6)


def test_studentized_range_quantile_equals_scipy_and_demsar_table():
    ks = list(range(2, 31)) + [40, 60]
    got = ask([{"op": "srange", "p": p, "k": k} for p in (0.95, 0.90) for k in ks])
    ref = [stats.studentized_range.ppf(p, k, np.inf) for p in (0.95, 0.90) for k in ks]
    assert got == pytest.approx(ref, rel=1e-6)
    # Demšar 2006, Table 5(a): q_0.05 = q / sqrt(2) for k = 2 .. 10, printed to three decimals (some truncated).
    demsar = [1.960, 2.343, 2.569, 2.728, 2.850, 2.949, 3.031, 3.102, 3.164]
    assert [q / math.sqrt(2) for q in got[:9]] == pytest.approx(demsar, abs=1e-3)


@pytest.mark.parametrize("x,y", [(NORMAL12, NORMAL12[::-1]), ([1, 2, 2, 3, 4, 4, 5], [2, 1, 2, 4, 3, 4, 6]),
                                 (SKEWED30[:10], NORMAL12[:10])])
def test_kendall_tau_b_equals_scipy(x, y):
    got = ask([{"op": "kendall", "x": x, "y": y}])[0]
    assert got == pytest.approx(stats.kendalltau(x, y).statistic, rel=1e-12)


def test_kendall_of_a_constant_side_is_nan():
    assert math.isnan(nan(ask([{"op": "kendall", "x": [1, 2, 3], "y": [5, 5, 5]}])[0]))
