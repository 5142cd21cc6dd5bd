"""scripts/thesis_differences.py on a run folder made here: three rows the thesis orders A < B < C
(smaller is better); ours A < C (every trial), B = A on every trial, C reversed against B."""
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "thesis_differences.py"
HEADER = "item,cell,cell_label,trial,recording,data_seed,algorithm,label,stage,grid_cell,params,metric,value,status\n"


def make_run(tmp, rows_b_extra=0.0):
    trials = [HEADER]
    values = {"A": [1.0 + 0.01 * i for i in range(12)]}
    values["B"] = [v + rows_b_extra for v in values["A"]]
    values["C"] = [v + 0.5 + 0.001 * i for i, v in enumerate(values["A"])]
    for label, vs in values.items():
        for i, v in enumerate(vs):
            # two grid cells: the optimum is the smaller one
            for g, x in enumerate((v, v + 1.0)):
                trials.append(f"{i},0,,{i},r{i},0,{label.lower()},{label},grid,{g},,rmse_deg,{x!r},ok\n")
    (tmp / "tables").mkdir(parents=True)
    (tmp / "trials.csv").write_text("".join(trials))
    mean = {k: sum(v) / len(v) for k, v in values.items()}
    thesis = {"A": 1.0, "B": 2.0, "C": 3.0}
    (tmp / "tables" / "t.csv").write_text(
        "algorithm,ours_mean,thesis_mean\n" + "".join(f"{k},{mean[k]!r},{thesis[k]}\n" for k in "ABC"))
    (tmp / "tables" / "t_ranks.csv").write_text(
        "algorithm,cell,label,average_rank,trials,methods,friedman_chi2,friedman_p,nemenyi_q_alpha,nemenyi_cd,alpha\n"
        "A,,A,1.5,12,3,1,1,2.3,0.96,0.05\nB,,B,1.5,12,3,1,1,2.3,0.96,0.05\nC,,C,3,12,3,1,1,2.3,0.96,0.05\n")
    (tmp / "tables" / "t.md").write_text("Metric: `rmse_deg` (smaller is better), per-trial optimum\n")
    return tmp


def run(tmp):
    out = subprocess.run([sys.executable, str(SCRIPT), str(tmp), "t", "--all"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_verdicts(tmp_path):
    out = run(make_run(tmp_path))
    assert "| A vs B | 1, 2 | +0 | 1 | 0.00 (< CD) | not separated |" in out, out
    # every trial C − A = 0.5 + ...: exact p = 2/4096, Holm over the two pairs that differ (A-B has no test)
    assert "| A vs C | 1, 3 | +0.505 | 0.00098 | 1.50 | confirmed |" in out, out
    assert "| B vs C | 2, 3 | +0.505 | 0.00098 | 1.50 | confirmed |" in out, out
    assert out.rstrip().endswith("confirmed: 2, not separated: 1, reversed: 0"), out


def test_a_table_mean_the_trials_do_not_give_is_an_error(tmp_path):
    d = make_run(tmp_path)
    t = d / "tables" / "t.csv"
    t.write_text(t.read_text().replace("A,1.055", "A,1.5", 1))
    out = subprocess.run([sys.executable, str(SCRIPT), str(d), "t"], capture_output=True, text=True)
    assert out.returncode != 0 and "the table says" in out.stderr, (out.stdout, out.stderr)
