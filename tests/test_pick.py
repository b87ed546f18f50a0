"""``optim pick``: the knee, pseudo-weights and limits on fronts whose answer is known in closed form, and
the design file as evaluate, analyze and design_from read it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from pymoo.mcdm.pseudo_weights import PseudoWeights

from optim.cli import main
from optim.errors import InputError
from optim.pick import RunFront, knee_index, pick, pseudo_weights
from tests.helpers import QTT_CONFIG, cli_error


def front_of(f1, f2, senses=("min", "min"), extra: dict | None = None) -> RunFront:
    """A bare front of two objectives (and one variable, x, the row's parameter)."""
    table = pd.DataFrame({"x": np.arange(len(f1), dtype=float), "cost_EUR": f1, "loss_W": f2, **(extra or {})})
    constraints = [c for c in table.columns if c.startswith("g_")]
    return RunFront(Path("run"), table, ["x"], ["cost_EUR", "loss_W"], list(senses), constraints)


def test_knee_of_a_convex_front_is_its_analytic_point():
    # √f1 + √f2 = 1 on [0, 1]²: the point nearest the ideal (0, 0) is (1/4, 1/4) by symmetry; the units
    # (×1000 and ×0.01) must not move it, since the front is normalised per objective
    t = np.linspace(0.0, 1.0, 2001)
    f1, f2 = t**2, (1.0 - t) ** 2
    chosen = pick(front_of(1000.0 * f1, 0.01 * f2), knee=True)
    assert f1[chosen.row] == pytest.approx(0.25, abs=1e-3)
    assert f2[chosen.row] == pytest.approx(0.25, abs=1e-3)
    assert "knee" in chosen.rule


def test_knee_of_an_asymmetric_front_matches_the_continuous_minimiser():
    # f2 = 1/f1 on f1 ∈ [1, 4]: normalised u = (f1 - 1)/3, v = (1/f1 - 1/4)/(3/4); the continuous minimiser of
    # u² + v² is found by scipy, and the discrete knee must sit next to it
    from scipy.optimize import minimize_scalar

    f1 = np.linspace(1.0, 4.0, 3001)
    distance = lambda a: ((a - 1) / 3) ** 2 + ((1 / a - 0.25) / 0.75) ** 2  # noqa: E731
    exact = minimize_scalar(distance, bounds=(1.0, 4.0), method="bounded", options={"xatol": 1e-10}).x
    index, _ = knee_index(np.column_stack([f1, 1.0 / f1]))
    assert f1[index] == pytest.approx(exact, abs=2e-3)


def test_a_maximised_objective_is_turned_before_the_knee():
    # the same front, with f2 maximised as -f2: the knee is the same row
    t = np.linspace(0.0, 1.0, 401)
    f1, f2 = t**2, (1.0 - t) ** 2
    minimised = pick(front_of(f1, f2), knee=True).row
    assert pick(front_of(f1, -f2, senses=("min", "max")), knee=True).row == minimised


def test_pseudo_weights_select_the_analytic_point_of_a_linear_front():
    # f1 + f2 = 1: the pseudo-weight of f1 is (1 - f1)/((1 - f1) + (1 - f2)) = 1 - f1, so weights (0.7, 0.3)
    # select f1 = 0.3
    f1 = np.linspace(0.0, 1.0, 1001)
    chosen = pick(front_of(f1, 1.0 - f1), weights="cost_EUR=7,loss_W=3")
    assert f1[chosen.row] == pytest.approx(0.3, abs=1e-9)
    assert "pseudo-weights" in chosen.rule


def test_pseudo_weights_agree_with_pymoo():
    rng = np.random.default_rng(3)
    theta = np.sort(rng.uniform(0, np.pi / 2, 60))
    F = np.column_stack([1 - np.cos(theta), 1 - np.sin(theta)]) * [3.0, 40.0]
    for weights in ([0.5, 0.5], [0.9, 0.1], [0.2, 0.8]):
        ours = pick(front_of(F[:, 0], F[:, 1]), weights=f"cost_EUR={weights[0]},loss_W={weights[1]}").row
        assert ours == PseudoWeights(np.array(weights)).do(F)
    np.testing.assert_allclose(pseudo_weights(F).sum(axis=1), 1.0)


def test_limits_select_the_best_feasible_row():
    rng = np.random.default_rng(7)
    f1 = np.sort(rng.uniform(10, 20, 50))
    f2 = 100.0 / f1 + rng.normal(0, 0.01, 50)
    g = np.where(np.arange(50) % 7 == 0, 0.5, -0.5)  # every 7th row violates a constraint
    front = front_of(f1, f2, extra={"g_stress": g})
    chosen = pick(front, limits="loss_W<=7.5")
    allowed = np.flatnonzero((f2 <= 7.5) & (g <= 0))
    assert chosen.row == allowed[np.argmin(f1[allowed])]
    # a limit on a variable, then the knee of what remains, normalised over the whole feasible front
    kneed = pick(front, limits="x>=30", knee=True)
    feasible = np.flatnonzero(g <= 0)
    F = np.column_stack([f1, f2])
    scaled = (F - F[feasible].min(axis=0)) / (F[feasible].max(axis=0) - F[feasible].min(axis=0))
    allowed = feasible[feasible >= 30]
    assert kneed.row == allowed[np.argmin(np.linalg.norm(scaled[allowed], axis=1))]
    assert pick(front, knee=True).row < 30  # the limit moved the choice


def test_ties_and_empty_selections_are_refused():
    f1 = np.array([1.0, 2.0, 2.0, 3.0])
    with pytest.raises(InputError, match=r"rows 1, 2 tie"):
        pick(front_of(f1, 4.0 - f1), knee=True)
    with pytest.raises(InputError, match=r"no feasible design of the front meets it; loss_W reaches 1 at best"):
        pick(front_of(f1, 4.0 - f1), limits="loss_W<=0.5")
    with pytest.raises(InputError, match=r"--weights: power_W is not an objective"):
        pick(front_of(f1, 4.0 - f1), weights="power_W=1")
    with pytest.raises(InputError, match=r"--limit: 'x<3': expected NAME<=V or NAME>=V"):
        pick(front_of(f1, 4.0 - f1), limits="x<3")
    with pytest.raises(InputError, match=r"--row 9: out of range"):
        pick(front_of(f1, 4.0 - f1), row=9)
    with pytest.raises(InputError, match=r"each is met alone \(1 meet cost_EUR <= 1, 1 meet loss_W <= 1\), never "):
        pick(front_of(f1, 4.0 - f1), limits="cost_EUR<=1,loss_W<=1")
    with pytest.raises(InputError, match=r"--weights: cost_EUR is given twice"):
        pick(front_of(f1, 4.0 - f1), weights="cost_EUR=1,cost_EUR=0")


# ------------------------------------------------------------------------------------------------
# from a run: pick → evaluate / analyze / design_from, as a user types it


def test_picked_design_evaluates_to_its_row(qtt_run, tmp_path, capsys):
    design = tmp_path / "design.yaml"
    assert main(["pick", str(qtt_run), "--knee", "--out", str(design)]) == 0
    document = yaml.safe_load(design.read_text())
    row = document["picked"]["row"]
    front = pd.read_csv(qtt_run / "pareto.csv")
    assert document["design"] == {name: front.loc[row, name] for name in document["design"]}
    assert document["units"]["r_B1_mm"] == "mm" and document["units"]["max_leg_force_kN"] == "kN"
    assert "knee" in document["picked"]["rule"] and document["feasible"] is True
    capsys.readouterr()
    assert main(["evaluate", QTT_CONFIG, "--design", str(design), "--json"]) == 0
    evaluated = yaml.safe_load(capsys.readouterr().out)
    # the same code on the same digits: the run's objectives exactly
    assert evaluated["objectives"] == document["objectives"]
    assert main(["analyze", QTT_CONFIG, "--design", str(design), "--out", str(tmp_path / "analysis")]) == 0
    assert (tmp_path / "analysis" / "leg_forces.csv").is_file()


def test_design_from_takes_a_design_file(qtt_run, tmp_path, capsys):
    design = tmp_path / "design.yaml"
    assert main(["pick", str(qtt_run), "--row", "0", "--out", str(design)]) == 0
    section = str(Path(QTT_CONFIG).with_name("qtt_section.yaml"))
    capsys.readouterr()
    assert main(["evaluate", section, "--set", f"problem.parameters.geometry.design_from={design}", "--json"]) == 0
    with_file = yaml.safe_load(capsys.readouterr().out)
    assert main(["evaluate", section, "--set",
                 f"problem.parameters.geometry.design_from={qtt_run / 'pareto.csv'}#row=0", "--json"]) == 0
    assert yaml.safe_load(capsys.readouterr().out) == with_file


def test_bad_picks_are_one_line(qtt_run, tmp_path, capsys):
    message = cli_error(capsys, ["pick", str(qtt_run), "--limit", "max_leg_force_kN<=1", "--out",
                                 str(tmp_path / "d.yaml")])
    assert message.startswith("--limit max_leg_force_kN <= 1: no feasible design of the front meets it")
    assert not (tmp_path / "d.yaml").exists()
    assert "is not an objective" in cli_error(capsys, ["pick", str(qtt_run), "--weights", "mass_kg=1"])
    assert "not a run directory" in cli_error(capsys, ["pick", str(tmp_path / "nowhere")])
    (tmp_path / "other.yaml").write_text("a: 1\n")
    assert "not a design file" in cli_error(capsys, ["evaluate", QTT_CONFIG, "--design", str(tmp_path / "other.yaml")])


def test_python_api_picks_as_the_cli(qtt_run, tmp_path):
    import optim

    chosen = optim.pick_design(qtt_run, limits="max_condition_number<=2.3", out=tmp_path / "api.yaml")
    limit = ["--limit", "max_condition_number<=2.3"]
    assert main(["pick", str(qtt_run), *limit, "--out", str(tmp_path / "cli.yaml")]) == 0
    from_cli = yaml.safe_load((tmp_path / "cli.yaml").read_text())
    assert chosen["design"] == from_cli["design"] and chosen["picked"]["rule"] == from_cli["picked"]["rule"]
    assert "best max_leg_force_kN (min)" in chosen["picked"]["rule"]


def test_a_picked_design_stands_on_its_front():
    from optim.pareto import standing_against_front

    front = np.array([[1.0, 3.0], [2.0, 2.0], [3.0, 1.0]])
    names, senses = ["a_kN", "b"], ["min", "min"]
    on_front = standing_against_front(front[1], front, names, senses)
    assert on_front == "on the front: its objectives are those of row 1 of 3"
    assert standing_against_front(np.array([2.5, 2.5]), front, names, senses).startswith("dominated by 1 of 3")
    # (2, 2) against (1.5, 1.5): a third worse, relative to the design's values
    assert "worse by 33.3 %" in standing_against_front(np.array([1.5, 1.5]), front, names, senses)


def test_edited_fronts_and_design_files_are_one_line_errors(qtt_run, tmp_path, capsys):
    import json
    import shutil

    edited = tmp_path / "edited"
    shutil.copytree(qtt_run, edited)
    table = pd.read_csv(edited / "pareto.csv")
    table.loc[2, "max_condition_number"] = np.nan
    table.to_csv(edited / "pareto.csv", index=False)
    assert "row 2: max_condition_number" in cli_error(capsys, ["pick", str(edited)])
    info = json.loads((qtt_run / "run.json").read_text())
    (edited / "run.json").write_text(json.dumps({**info, "status": "failed", "message": "no feasible design"}))
    assert "it has no front to choose from" in cli_error(capsys, ["pick", str(edited)])
    message = cli_error(capsys, ["pick", str(qtt_run), "--out", str(tmp_path)])
    assert message.startswith(f"--out {tmp_path}: is a directory")
    design = tmp_path / "deep" / "er" / "design.yaml"  # --out's directories are made
    assert main(["pick", str(qtt_run), "--out", str(design)]) == 0
    capsys.readouterr()
    other = design.read_text().replace("problem: qtt", "problem: fast_cable")
    (tmp_path / "other.yaml").write_text(other)
    assert "a design of problem 'fast_cable', expected one of 'qtt'" in cli_error(
        capsys, ["evaluate", QTT_CONFIG, "--design", str(tmp_path / "other.yaml")])
    assert "no such file" in cli_error(capsys, ["evaluate", QTT_CONFIG, "--design", str(tmp_path / "none.yaml")])
