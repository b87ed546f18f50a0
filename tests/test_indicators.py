"""Comparisons that cannot mislead (issue 17): indicators that are properties of a front, flags that read as
they look, statistics that say what a handful of seeds can show, and one normalisation in every figure.

Fronts are ZDT1's (f2 = 1 − √f1 on the Pareto front, Zitzler, Deb & Thiele 2000), whose raw hypervolume
moocore computes exactly; the runs are short QTT runs of configs/qtt.yaml.
"""

from __future__ import annotations

import json
from pathlib import Path

import moocore
import numpy as np
import pandas as pd
import pytest
from helpers import QTT_CONFIG

from optim.cli import main
from optim.statistics import a12, rank_sum, runs_needed, smallest_p


def zdt1(n: int, shift: float = 0.0) -> np.ndarray:
    f1 = np.linspace(0.0, 1.0, n)
    return np.c_[f1, 1.0 - np.sqrt(f1) + shift]


@pytest.fixture
def fronts(tmp_path) -> dict[str, Path]:
    out = {}
    for name, F in (("a", zdt1(20)), ("b", zdt1(30, 0.05)), ("better", zdt1(60, -0.02))):
        path = tmp_path / f"{name}.csv"
        pd.DataFrame(F, columns=["f1", "f2"]).to_csv(path, index=False)
        out[name] = path
    return out


def compared(capsys, *argv: str) -> dict:
    assert main(["compare", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def hypervolumes(result: dict) -> dict[str, float]:
    return {row["label"]: row["hypervolume"] for row in result["fronts"]}


def test_a_fixed_reference_point_gives_the_front_its_own_raw_hypervolume(fronts, capsys):
    """With --reference the hypervolume is moocore's on the raw values, whatever else is compared."""
    alone = hypervolumes(compared(capsys, str(fronts["a"]), "--minimize", "f1,f2", "--reference", "1.1,1.1"))["a"]
    beside = compared(capsys, str(fronts["a"]), str(fronts["better"]), "--minimize", "f1,f2", "--reference", "1.1,1.1")
    exact = moocore.hypervolume(zdt1(20), ref=np.array([1.1, 1.1]))
    assert alone == beside["fronts"][0]["hypervolume"]
    assert abs(alone - exact) <= 1e-12
    assert beside["hypervolume"].startswith("raw")


def test_the_union_normalisation_moves_with_the_company_and_says_so(fronts, capsys):
    alone = compared(capsys, str(fronts["a"]), "--minimize", "f1,f2")
    beside = compared(capsys, str(fronts["a"]), str(fronts["better"]), "--minimize", "f1,f2")
    assert hypervolumes(alone)["a"] != pytest.approx(hypervolumes(beside)["a"], rel=1e-3)
    assert beside["normalisation"].startswith("by the union of these fronts")


def test_fixed_bounds_give_the_same_normalised_hypervolume_in_every_company(fronts, capsys):
    alone = compared(capsys, str(fronts["a"]), "--minimize", "f1,f2", "--bounds", "0,0:1,1")
    beside = compared(capsys, str(fronts["a"]), str(fronts["better"]), "--minimize", "f1,f2", "--bounds", "0,0:1,1")
    assert hypervolumes(alone)["a"] == hypervolumes(beside)["a"]
    assert abs(hypervolumes(alone)["a"] - moocore.hypervolume(zdt1(20), ref=np.array([1.1, 1.1]))) <= 1e-12
    assert beside["normalisation"].startswith("fixed by --bounds")
    from_file = compared(capsys, str(fronts["a"]), "--minimize", "f1,f2", "--bounds", str(fronts["a"]))
    assert from_file["ideal"] == [0.0, 0.0] and from_file["nadir"] == [1.0, 1.0]


@pytest.mark.parametrize("flags", [["--minimize", "f1", "--minimize", "f2"], ["--minimize", "f1,f2"],
                                   ["--minimize", "f1", "f2"]], ids=["repeated", "comma", "listed"])
def test_objective_flags_accumulate_and_never_swallow_a_file(fronts, capsys, flags):
    assert main(["compare", str(fronts["a"]), str(fronts["b"]), *flags]) == 0
    expected = capsys.readouterr().out
    assert expected.startswith("objectives: f1 (min), f2 (min)")
    assert main(["compare", *flags, str(fronts["a"]), str(fronts["b"])]) == 0  # the files after the flag
    assert capsys.readouterr().out == expected


def test_headerless_fronts_and_a_reference_set(tmp_path, fronts, capsys):
    """moocore's and jMetal's files (numbers only, spaces) are fronts f1…fk; --reference-set is IGD+'s target."""
    numbers = tmp_path / "FUN.txt"
    np.savetxt(numbers, zdt1(20))
    best = tmp_path / "zdt1_true.txt"
    np.savetxt(best, zdt1(1000))
    plain = compared(capsys, str(numbers), str(fronts["b"]), "--minimize", "f1,f2")
    assert plain["objectives"] == ["f1", "f2"] and [r["points"] for r in plain["fronts"]] == [20, 30]
    to_truth = compared(capsys, str(numbers), str(fronts["b"]), "--minimize", "f1,f2", "--reference-set", str(best))
    assert to_truth["indicators_to"] == "--reference-set (1000 points)"
    igd = {r["label"]: r["igd_plus"] for r in to_truth["fronts"]}
    # a 20-point sample of the true front is off it by its gaps only (0.012); b, ZDT1 lifted by 0.05 in f2, by
    # about that lift (0.041: 0.05 over the union's range of 1.05, less what a step along f1 saves)
    assert 0 < igd["FUN"] < 0.02 and 0.03 < igd["b"] < 0.05


def test_negative_or_non_finite_percentages_are_refused(fronts, capsys):
    for value in ("-5", "nan", "inf"):
        with pytest.raises(SystemExit) as stop:
            main(["compare", str(fronts["a"]), str(fronts["b"]), "--minimize", "f1,f2", "--baseline", "a",
                  "--fail-if-worse", value])
        assert stop.value.code == 2
        assert capsys.readouterr().err.splitlines() == [
            f"error: optim compare: argument --fail-if-worse: got '{value}', expected a percentage from 0 to 100 "
            "(see optim compare --help)"]


def test_three_runs_per_group_cannot_reach_significance_and_the_output_says_so():
    assert smallest_p(3, 3) == pytest.approx(0.1) and runs_needed(0.05) == 4 and runs_needed(0.01) == 5
    small = rank_sum([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    assert small["p_value"] is None and small["a12"] == 0.0 and small["effect"] == "large"
    assert "3 and 3 runs cannot reach p < 0.05" in small["note"] and "at least 4 runs per group" in small["note"]
    enough = rank_sum([1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0])
    assert enough["p_value"] == pytest.approx(2 / 70) and enough["significant"]
    assert a12([1, 2, 3], [1, 2, 3]) == 0.5 and a12([2, 3], [1, 1]) == 1.0


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory) -> list[Path]:
    """Population 20 and 40 on the same evaluation budget, under qtt.yaml's problem.hypervolume_bounds."""
    runs = []
    for pop, n_gen in ((20, 60), (40, 30)):
        out = tmp_path_factory.mktemp("runs") / f"pop{pop}"
        assert main(["run", QTT_CONFIG, "--out", str(out), "--quiet", "--set", f"algorithm.pop_size={pop}",
                     "--set", f"algorithm.termination.n_gen={n_gen}"]) == 0
        runs.append(out)
    return runs


def test_the_run_hypervolume_is_comparable_across_runs_and_equals_compare(two_runs, capsys):
    """history.csv's last hypervolume is compare's of pareto.csv: both under the config's fixed bounds."""
    result = compared(capsys, *map(str, two_runs))
    assert result["normalisation"].startswith("fixed by the runs' problem.hypervolume_bounds")
    for run in two_runs:
        info = json.loads((run / "run.json").read_text(encoding="utf-8"))
        last = pd.read_csv(run / "history.csv")["hypervolume"].iloc[-1]
        assert info["hypervolume_bounds"] == {"ideal": [15.5, 1.75], "nadir": [19.5, 2.6]}
        assert info["hypervolume"] == last
        assert hypervolumes(result)[run.name] == pytest.approx(last, rel=1e-12, abs=1e-15)
    union = compared(capsys, *map(str, two_runs), "--bounds", "union")  # still available, and named
    assert union["normalisation"].startswith("by the union of these fronts")
    assert hypervolumes(union) != hypervolumes(result)


def test_convergence_curves_share_one_normalisation_and_budget(two_runs, tmp_path, capsys):
    assert main(["plot", *map(str, two_runs), "--out", str(tmp_path / "fig")]) == 0
    capsys.readouterr()
    data = pd.read_csv(tmp_path / "fig" / "convergence.csv")
    assert data["normalisation"].nunique() == 1 and "the same for every run" in data["normalisation"].iloc[0]
    ends = data.groupby("run").last()
    assert list(ends["evaluations"]) == [1200, 1200]  # one budget: 20 × 60 and 40 × 30
    result = compared(capsys, *map(str, two_runs))
    hv = hypervolumes(result)
    assert ends.loc["pop20", "hypervolume"] / ends.loc["pop40", "hypervolume"] == pytest.approx(
        hv["pop20"] / hv["pop40"], rel=1e-12)


def test_plot_takes_csvs_and_writes_to_a_new_directory_of_its_own(two_runs, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    before = sorted(p.name for p in two_runs[0].iterdir())
    assert main(["plot", str(two_runs[0] / "pareto.csv"), str(two_runs[1]), "--format", "png,svg"]) == 0
    assert sorted(p.name for p in two_runs[0].iterdir()) == before  # nothing written into a run
    made = list((tmp_path / "results" / "plots").iterdir())
    assert len(made) == 1 and made[0].name.startswith("plot-")
    assert {"pareto.png", "pareto.svg"} <= {p.name for p in made[0].iterdir()}
