"""Comparing fronts, sweeping configs (local pool and Dask), and the figures of runs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from optim import indicators
from optim.cli import main

ROOT = Path(__file__).resolve().parents[1]
QTT = ROOT / "configs" / "qtt.yaml"


def zdt1_front(n: int) -> np.ndarray:
    """The true ZDT1 front f2 = 1 − √f1 (Zitzler, Deb & Thiele 2000), sampled at n points."""
    f1 = np.linspace(0.0, 1.0, n)
    return np.column_stack([f1, 1.0 - np.sqrt(f1)])


def brute_force_epsilon(front: np.ndarray, reference: np.ndarray) -> float:
    """Additive ε: max over reference points of min over front points of max_k (a_k − r_k)."""
    return float(np.max(np.min(np.max(front[:, None, :] - reference[None, :, :], axis=2), axis=0)))


def test_indicators_against_pymoo_and_closed_forms():
    """HV of a dense ZDT1 front → 2/3 + 0.21 for ref (1.1, 1.1); IGD+ equals pymoo's; ε by brute force."""
    from pymoo.indicators.igd_plus import IGDPlus

    front = zdt1_front(2001)
    ref = np.array([1.1, 1.1])
    # ∫₀¹ √x dx = 2/3 under the front, plus the 0.1-wide strips beyond it: 0.1 + 0.1 + 0.01
    assert indicators.hypervolume(front, ref) == pytest.approx(2 / 3 + 0.21, abs=1e-3)
    approximation = zdt1_front(11) + 0.02
    assert indicators.igd_plus(approximation, front) == pytest.approx(IGDPlus(front).do(approximation), rel=1e-12)
    assert indicators.epsilon_additive(approximation, front) == pytest.approx(
        brute_force_epsilon(approximation, front), abs=1e-12)
    # shifted copy of the same samples: ε is the shift
    assert indicators.epsilon_additive(approximation, zdt1_front(11)) == pytest.approx(0.02, abs=1e-12)


def test_dominated_and_duplicated_points_change_nothing():
    """Adding dominated points and duplicates leaves hypervolume, IGD+ and ε unchanged."""
    front = zdt1_front(21)
    ref = np.array([1.1, 1.1])
    noisy = np.vstack([front, front[::3], front + 0.05, [[1.0, 1.0]]])
    assert indicators.hypervolume(noisy, ref) == pytest.approx(indicators.hypervolume(front, ref), rel=1e-12)
    target = zdt1_front(101)
    assert indicators.epsilon_additive(noisy, target) == pytest.approx(indicators.epsilon_additive(front, target))
    assert indicators.coverage(noisy, front) == 1.0


def write_run(directory: Path, F: np.ndarray, names=("f1", "f2"), senses=("min", "min")) -> Path:
    """A minimal completed run directory: pareto.csv and run.json."""
    directory.mkdir(parents=True)
    pd.DataFrame(F, columns=list(names)).to_csv(directory / "pareto.csv", index=False)
    objectives = [{"name": n, "sense": s, "unit": "1"} for n, s in zip(names, senses, strict=True)]
    (directory / "run.json").write_text(json.dumps({"status": "completed", "objectives": objectives}))
    return directory


def test_compare_dominating_fronts_and_the_regression_gate(tmp_path, capsys):
    """B = A shifted by +0.1: C(A, B) = 1, C(B, A) = 0, HV(B) < HV(A); the gate trips at the right PCT."""
    a = write_run(tmp_path / "a", zdt1_front(15))
    b = write_run(tmp_path / "b", zdt1_front(15) + 0.1)
    assert main(["compare", str(a), str(b), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    rows = {r["label"]: r for r in result["fronts"]}
    assert result["coverage"]["a"]["b"] == 1.0 and result["coverage"]["b"]["a"] == 0.0
    assert rows["b"]["hypervolume"] < rows["a"]["hypervolume"]
    drop = 100 * (1 - rows["b"]["hypervolume"] / rows["a"]["hypervolume"])
    assert main(["compare", str(a), str(b), "--baseline", "a", "--fail-if-worse", f"{drop + 0.01}"]) == 0
    assert main(["compare", str(a), str(b), "--baseline", "a", "--fail-if-worse", f"{drop - 0.01}"]) == 1
    assert "REGRESSION b: hypervolume" in capsys.readouterr().err
    assert main(["compare", str(a), str(b), "--baseline", "b", "--fail-if-worse", "0"]) == 0  # a is better


def test_compare_matches_objectives_by_name_and_refuses_mismatches(tmp_path, capsys):
    """Columns in another order are matched by name; other objectives or an unfinished run are refused."""
    a = write_run(tmp_path / "a", zdt1_front(5))
    swapped = write_run(tmp_path / "swapped", zdt1_front(5)[:, ::-1], names=("f2", "f1"))
    assert main(["compare", str(a), str(swapped), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["coverage"]["a"]["swapped"] == 1.0 and result["coverage"]["swapped"]["a"] == 1.0
    other = write_run(tmp_path / "other", zdt1_front(5), names=("g1", "g2"))
    assert main(["compare", str(a), str(other)]) == 2
    assert "differ from" in capsys.readouterr().err
    (tmp_path / "a" / "run.json").write_text(json.dumps({"status": "interrupted"}))
    assert main(["compare", str(a), str(swapped)]) == 2
    assert "run is interrupted" in capsys.readouterr().err


def sweep_file(tmp_path: Path, **extra) -> Path:
    # 3 generations stay outside qtt.yaml's hypervolume_bounds (hypervolume 0); the union normalisation ranks them
    content = {"base": str(QTT), "set": {"algorithm.termination.n_gen": 3, "problem.hypervolume_bounds": None},
               "grid": {"algorithm.pop_size": [12, 16]}, "seeds": [1, 2], **extra}
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(content))
    return path


def without_timings(path: Path) -> pd.DataFrame:
    return pd.read_csv(path).drop(columns=["wall_time_s"]).sort_values("case").reset_index(drop=True)


def test_sweep_on_dask_equals_the_local_pool_and_resumes(tmp_path, capsys):
    """4 cases on a real Dask LocalCluster (2 workers) give the local pool's summary; a re-run skips them."""
    path = sweep_file(tmp_path)
    assert main(["sweep", str(path), "--out", str(tmp_path / "local"), "--workers", "2", "--quiet"]) == 0
    assert main(["sweep", str(path), "--out", str(tmp_path / "dask"), "--executor", "dask", "--workers", "2",
                 "--quiet"]) == 0
    local = without_timings(tmp_path / "local" / "summary.csv")
    dask = without_timings(tmp_path / "dask" / "summary.csv")
    pd.testing.assert_frame_equal(local, dask)
    assert list(local["case"]) == sorted(["pop_size=12-seed=1", "pop_size=12-seed=2", "pop_size=16-seed=1",
                                          "pop_size=16-seed=2"])
    assert (local["status"] == "ok").all() and (local["hypervolume"] >= 0).all() and local["hypervolume"].max() > 0
    stamp = (tmp_path / "local" / "pop_size=12-seed=1" / "run.json").stat().st_mtime_ns
    capsys.readouterr()
    assert main(["sweep", str(path), "--out", str(tmp_path / "local")]) == 0
    assert "4 already finished, 0 to run" in capsys.readouterr().err
    assert (tmp_path / "local" / "pop_size=12-seed=1" / "run.json").stat().st_mtime_ns == stamp


def test_a_failing_case_is_recorded_and_the_others_finish(tmp_path):
    """A case that validates but finds nothing feasible (r_B2 ≤ r_P on, r_B2 ≥ 2000 mm) fails with its message; the
    other case runs. (A case that does not validate stops the whole sweep first: tests/test_sweep_signals.py.)"""
    infeasible = {"problem.constraints.r_B2_le_r_P": True, "problem.variables.r_B2_mm": [2000.0, 3000.0]}
    path = sweep_file(tmp_path, grid=None, cases=[infeasible, {"algorithm.pop_size": 12}], seeds=[1])
    assert main(["sweep", str(path), "--out", str(tmp_path / "s"), "--quiet"]) == 1
    summary = pd.read_csv(tmp_path / "s" / "summary.csv").set_index("case")
    failed = "r_B2_le_r_P=true-r_B2_mm=2000.0_3000.0-seed=1"
    assert summary.loc[failed, "status"] == "failed"
    assert summary.loc[failed, "error"] == "no feasible design found; relax constraints or run longer"
    assert summary.loc["pop_size=12-seed=1", "status"] == "ok"
    assert (tmp_path / "s" / "pop_size=12-seed=1" / "pareto.csv").exists()


def test_plot_figures_have_the_expected_series(tmp_path):
    """Two fronts overlaid give two lines; parallel coordinates one line per design; convergence one per run."""
    from optim.plotting import convergence_figure, parallel_coordinates_figure, pareto_figure

    fig = pareto_figure([("a", zdt1_front(5)), ("b", zdt1_front(7) + 0.1)], ["f1", "f2"], ["min", "min"])
    assert len(fig.axes[0].lines) == 2
    fig3 = pareto_figure([("a", np.random.default_rng(1).random((6, 3)))], ["f1", "f2", "f3"], ["min"] * 3)
    assert sum(len(ax.collections) for ax in fig3.axes) == 6  # 3 × 3 grid, off-diagonal scatters
    X = np.random.default_rng(2).random((9, 4))
    fig = parallel_coordinates_figure(X, ["a", "b", "c", "d"], np.zeros(4), np.ones(4), X[:, 0], "a")
    assert len(fig.axes[0].lines) == 9
    fig = convergence_figure([("r1", np.arange(1, 6), np.linspace(0, 1, 5)), ("r2", np.arange(1, 4), np.ones(3))])
    assert len(fig.axes[0].lines) == 2


def test_plot_command_writes_the_pngs(tmp_path, capsys):
    """`plot RUN RUN` writes pareto.png, one parallel-coordinates figure per run, convergence.png and its data."""
    runs = []
    for seed in (1, 2):
        out = tmp_path / f"r{seed}"
        assert main(["run", str(QTT), "--out", str(out), "--quiet", "--seed", str(seed), "--set",
                     "algorithm.pop_size=12", "--set", "algorithm.termination.n_gen=3"]) == 0
        runs.append(str(out))
    assert main(["plot", *runs, "--out", str(tmp_path / "plots")]) == 0
    names = sorted(p.name for p in (tmp_path / "plots").iterdir())
    assert names == ["convergence.csv", "convergence.png", "parallel_r1.png", "parallel_r2.png", "pareto.png"]
    assert all((tmp_path / "plots" / n).stat().st_size > 5000 for n in names if n.endswith(".png"))
