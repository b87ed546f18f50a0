"""Robust design (optim.problem.robust, issue 29): the robust counterpart of each term, in both solver paths.

- On a linear-Gaussian problem whose robust optimum has a closed form (the demand constraint's mean + 3σ), the
  robust values are the closed form to rounding, NSGA-II's and the NLP's fronts lie on the robust boundary, and
  the Monte Carlo verification meets the constraint in Φ(3) of the samples.
- The spreads are the exact first-order ones: against central differences of the problem's own numeric terms
  on QTT with its shop tolerances.
- With zero tolerances a robust run is the nominal run, designs and objectives bit for bit.
- Bad robust sections are one line naming the key path.
"""

from __future__ import annotations

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.stats import norm

import optim
from optim.api import assemble_config
from optim.errors import InputError
from optim.inputs import Struct
from optim.problem import Constraint, ModelProblem, Objective, Variable
from optim.problem.robust import RobustModel, RobustSpec
from optim.problem.uncertain import UncertainModel, UncertainParameter
from optim.problems.qtt import TABLE_3_DESIGN
from optim.sampling import InputTolerance
from optim.schema import Float, StrictModel
from optim.tolerance_spec import read_tolerances

ROOT = Path(__file__).resolve().parents[1]
SHOP = ROOT / "configs" / "tolerances" / "qtt_shop.yaml"

DESIGN = Struct("x", {"x_m": 1, "y_m": 1})
DEMAND = Struct("p", {"demand": 1})
#: the tolerances of the linear problem: σ of x, y and of the demand
SIGMA_X, SIGMA_Y, SIGMA_DEMAND = 0.05, 0.05, 0.1


class DemandParameters(StrictModel):
    demand: Float = 2.0


class LinearDemand(ModelProblem):
    """Two members x, y carry a demand d at two load cases (d, 2d): x + y ≥ 2d; minimise x and y.

    The terms are linear in (x, y, d), so the first-order robust counterpart is exact: the robust constraint is
    (2d − x − y + k·√(4σ_d² + σ_x² + σ_y²)) / 4 ≤ 0 and each robust objective x + k·σ_x, y + k·σ_y.
    """

    name = "linear_demand"
    title = "two members carrying an uncertain demand"
    Parameters = DemandParameters
    variable_specs = (Variable("x_m", 0.0, 10.0, "m", "member x"), Variable("y_m", 0.0, 10.0, "m", "member y"))
    objective_specs = (Objective("x_size_m", "min", "m", "x"), Objective("y_size_m", "min", "m", "y"))
    constraint_specs = (Constraint("demand_met", "x + y ≥ (1 + case) d"),)

    def build_point_function(self):
        x, case, p = DESIGN.symbol(), ca.SX.sym("case", 1), DEMAND.symbol()
        need = (1.0 + case[0]) * p[0]
        return ca.Function("demand", [x, case, p], [x[0] + 0 * need, x[1] + 0 * need, (need - x[0] - x[1]) / 4.0],
                           ["x", "case", "p"], ["x_size", "y_size", "shortfall"])

    def operating_points(self):
        return np.array([[0.0], [1.0]])

    def design_inputs(self, X, xp):
        return DESIGN.columns(X, xp)

    def shared_inputs(self):
        return [DEMAND.pack({"demand": self.parameters.demand})]

    def terms(self, raw, X, xp):
        return ({"x_size_m": [raw["x_size"]], "y_size_m": [raw["y_size"]]}, {"demand_met": [raw["shortfall"]]})

    def uncertain_parameters(self):
        return [UncertainParameter("demand", "1", self.parameters.demand, DEMAND, "demand", 1.0)]


def linear_config(measure: str = "mean_plus_k_sigma", algorithm: dict | None = None) -> dict:
    return {
        "problem": {"name": "test_robust:LinearDemand"},
        "algorithm": algorithm or {"name": "nsga2", "pop_size": 40, "termination": {"n_gen": 80}, "seed": 1},
        "robust": {"measure": measure, "k": 3,
                   "tolerances": {"x_m": {"distribution": "normal", "sigma": SIGMA_X},
                                  "y_m": {"distribution": "normal", "sigma": SIGMA_Y},
                                  "demand": {"distribution": "normal", "sigma": SIGMA_DEMAND}},
                   "verification": {"samples": 4096, "seed": 2}},
    }


#: the closed-form robust boundary: x + y = 2d + 3√(4σ_d² + σ_x² + σ_y²)
BOUNDARY = 4.0 + 3.0 * math.sqrt(4 * SIGMA_DEMAND**2 + SIGMA_X**2 + SIGMA_Y**2)


def test_the_robust_values_of_a_linear_problem_are_the_closed_form():
    problem = assemble_config(linear_config()).problem
    X = np.array([[1.0, 2.0], [2.5, 2.2], [4.0, 0.5]])
    evaluation = problem.evaluate(X)
    assert evaluation.F == pytest.approx(X + 3.0 * np.array([SIGMA_X, SIGMA_Y]), abs=1e-14)
    assert evaluation.G[:, 0] == pytest.approx((BOUNDARY - X.sum(axis=1)) / 4.0, abs=1e-14)
    nominal = problem.nominal_problem.evaluate(X)
    assert nominal.F == pytest.approx(X, abs=0.0)  # the nominal problem is left as it was
    box = assemble_config(linear_config("worst_case_linear")).problem.evaluate(X)
    # the linearised box bound: each input at 3σ (a normal input's extent), |∂g/∂u| summed: 2·0.3 + 0.15 + 0.15
    assert box.G[:, 0] == pytest.approx((4.0 + 0.9 - X.sum(axis=1)) / 4.0, abs=1e-14)


@pytest.mark.parametrize("algorithm", [
    {"name": "nsga2", "pop_size": 40, "termination": {"n_gen": 200}, "seed": 1},
    {"name": "nlp", "n_levels": 5},
], ids=["nsga2", "nlp"])
def test_both_solver_paths_find_the_closed_form_robust_front(algorithm):
    result = optim.run(linear_config(algorithm=algorithm))
    front = result.pareto
    total = front["x_m"] + front["y_m"]
    # every front design on the robust side of x + y = 2d + 3σ_g, and on it: IPOPT to its tolerance, NSGA-II to
    # its convergence in 200 generations (the median design within 0.5 % of the boundary)
    assert np.all(total >= BOUNDARY - 1e-6)
    if algorithm["name"] == "nlp":  # the ε-constraint's anchors (x or y at its bound 0) may be weakly Pareto
        inside = (front["x_m"] > 1e-6) & (front["y_m"] > 1e-6)
        assert inside.sum() >= 3 and np.max(total[inside] - BOUNDARY) < 1e-6
    else:
        assert np.median(total - BOUNDARY) < 0.005 * BOUNDARY
    assert front["x_size_m"].to_numpy() == pytest.approx(front["x_m"] + 3 * SIGMA_X, abs=1e-12)
    assert front["nominal_x_size_m"].to_numpy() == pytest.approx(front["x_m"].to_numpy(), abs=0.0)
    # the verification: the constraint's margin is 3σ of a normal, so it holds in Φ(3) = 99.865 % of the
    # samples; 4096 scrambled Sobol points estimate that share to about ±0.1 % (binomial, 5.6 expected misses)
    on_boundary = (total - BOUNDARY) < 1e-3
    share = front["mc_feasible_share"].to_numpy()
    assert np.all(share[on_boundary] == pytest.approx(norm.cdf(3.0), abs=2e-3))
    assert np.all(share >= 0.99)
    # x's 99.865 % quantile is x + 3σ_x: the robust value, to the sampling error of a ±3σ quantile (≈ 1 %)
    assert front["mc_q_high_x_size_m"].to_numpy() == pytest.approx(front["x_size_m"].to_numpy(), rel=1e-2)
    assert not front["mc_linearisation_poor"].any()
    verification = result.info["robust"]["verification"]
    assert verification["status"] == "done" and verification["designs_below_99_percent"] == 0
    assert result.info["robust"]["inputs"]["demand"]["std"] == SIGMA_DEMAND


def qtt_spec(scale: float = 1.0) -> RobustSpec:
    nominal = optim.load_problem("qtt")
    model = UncertainModel(nominal)
    _, inputs = read_tolerances(SHOP, model.names, model.units, {p.name: p.nominal for p in model.parameters})
    return RobustSpec(tuple(InputTolerance(t.name, t.distribution, t.unit, t.nominal, t.width * scale)
                            for t in inputs))


def test_the_spreads_are_the_first_order_ones_by_central_differences():
    """σ of every leg-force, leg-length and conditioning term at every pose of QTT's Table 3 design, from the
    compiled forward derivatives, against σ from central differences of the problem's own numeric terms."""
    problem = optim.load_problem("qtt")
    spec = qtt_spec()
    robust = RobustModel(problem, spec)
    X = {name: np.array([TABLE_3_DESIGN[name]]) for name in problem.variable_names}
    raw = problem.evaluate_points(X)
    objective_terms, constraint_terms = problem.numeric_terms(raw, X, 1)
    z0 = robust.z_of(X)[0]

    def terms_at(z):
        outputs = robust.model.raw_outputs(z[None, :])
        columns = {name: np.array([z[j]]) for j, name in enumerate(problem.variable_names)}
        objectives, constraints = problem.numeric_terms(outputs, columns, 1)
        return objectives, constraints, outputs

    derivatives = []
    for tolerance, position in zip(spec.inputs, robust.positions, strict=True):
        step = 1e-4 * max(1.0, abs(z0[position]))  # central differences: error O(h²) ≈ 1e-8 relative
        up, down = z0.copy(), z0.copy()
        up[position] += step
        down[position] -= step
        derivatives.append((terms_at(up), terms_at(down), step, tolerance.std))
    def values(found, term, shape):
        """A term's numeric values (or a numeric-only objective's model output) from terms_at's result."""
        if term.kind == "output":
            return found[2][robust.outputs[term.name][0]]
        return np.broadcast_to(found[0 if term.kind == "objective" else 1][term.name][term.index], shape)

    checked = 0
    spreads, _ = robust.spreads(X, 1)
    for term, spread in zip(robust.terms, spreads, strict=True):
        source = objective_terms if term.kind == "objective" else constraint_terms
        nominal_value = raw[robust.outputs[term.name][0]] if term.kind == "output" else np.broadcast_to(
            source[term.name][term.index], (1, *np.shape(source[term.name][term.index])[1:]))
        shape = nominal_value.shape
        variance = sum(((values(up, term, shape) - values(down, term, shape)) / (2 * step) * std) ** 2
                       for up, down, step, std in derivatives)
        exact = robust.aligned(term, spread, nominal_value)
        finite = np.sqrt(variance)
        scale = np.max(np.abs(finite)) + 1e-300
        assert np.max(np.abs(exact - finite)) <= 1e-5 * scale, (term, np.max(np.abs(exact - finite)) / scale)
        checked += exact.size
    assert checked > 700  # 33 poses × (12 force + 12 length terms + κ) and more: every term was compared


def test_the_spread_function_gives_the_models_own_outputs_bit_for_bit():
    """A robust evaluation is one compiled call: its nominal outputs are the problem's evaluate_points', to the bit."""
    problem = optim.load_problem("qtt")
    robust = RobustModel(problem, qtt_spec())
    rng = np.random.default_rng(3)
    X = {v.name: v.lower + rng.random(40) * (v.upper - v.lower) for v in problem.variables}
    _, outputs = robust.spreads(X, 40)
    expected = problem.evaluate_points(X)
    assert set(outputs) == set(expected)
    for name, value in expected.items():
        assert np.array_equal(outputs[name], value, equal_nan=True), name


def test_zero_tolerances_give_the_nominal_run_bit_for_bit():
    settings = {"algorithm.pop_size": 20, "algorithm.termination.n_gen": 8}
    nominal = optim.run("configs/qtt.yaml", settings)
    zero = {name: {"distribution": "uniform", "half_width": 0.0} for name in ("r_B1_mm", "alpha_3_deg",
                                                                            "payload_mass_kg")}
    robust = optim.run("configs/qtt.yaml", {**settings, "robust": {"tolerances": zero,
                                                                     "verification": {"samples": 16}}})
    names = [*nominal.pareto.columns]
    assert np.array_equal(nominal.pareto[names].to_numpy(), robust.pareto[names].to_numpy())
    for objective in ("max_leg_force_kN", "max_condition_number"):
        assert np.array_equal(robust.pareto[objective], robust.pareto[f"nominal_{objective}"])
    assert robust.pareto["mc_feasible_share"].eq(1.0).all()  # nothing varies: every sample is the design


@pytest.mark.parametrize(("robust", "expected"), [
    ({"tolerances": {"r_B1": {"distribution": "uniform", "half_width": 1.0}}},
     "robust.tolerances.r_B1: unknown input; did you mean 'r_B1_mm'?"),
    ({"tolerances": {"r_B1_mm": {"distribution": "uniform", "half_width_percent": 1.0}}},
     "robust.tolerances.r_B1_mm.half_width_percent: got 1, expected half_width in mm: a design variable's value "
     "changes with the design"),
    ({"tolerances": "tolerances/none.yaml"}, "no such tolerance file"),
    ({"tolerances": {}, "measure": "worst"},
     "robust.measure: got 'worst', expected 'mean_plus_k_sigma' or 'worst_case_linear'"),
])
def test_a_bad_robust_section_is_one_line(robust, expected):
    with pytest.raises(InputError) as caught:
        assemble_config("configs/qtt.yaml", {"robust": robust})
    message = caught.value.message
    assert expected in message and "\n" not in message


def test_compare_puts_a_nominal_front_under_the_robust_runs_tolerances(tmp_path, capsys):
    """`optim compare NOMINAL ROBUST`: every front's Monte Carlo share under the robust run's tolerances, the
    robust front's from its own verification columns, the nominal front's sampled by the same model."""
    from optim.cli import main

    settings = ["--set", "algorithm.pop_size=12", "--set", "algorithm.termination.n_gen=3", "--quiet"]
    assert main(["run", "configs/qtt.yaml", "--out", str(tmp_path / "nominal"), *settings]) == 0
    shop = {"tolerances": {"payload_mass_kg": {"distribution": "uniform", "half_width_percent": 5.0},
                           "r_B2_mm": {"distribution": "uniform", "half_width": 1.0}},
            "verification": {"samples": 64, "seed": 3}}
    assert main(["run", "configs/qtt.yaml", "--out", str(tmp_path / "robust"), *settings,
                 "--set", f"robust={shop}"]) == 0
    capsys.readouterr()
    assert main(["compare", str(tmp_path / "nominal"), str(tmp_path / "robust"), "--json"]) == 0
    import json

    found = json.loads(capsys.readouterr().out)["robust"]
    assert found["tolerances_of"] == "robust" and found["samples"] == 64
    nominal_row, robust_row = found["rows"]
    assert (nominal_row["kind"], robust_row["kind"]) == ("nominal", "robust")
    import pandas as pd

    robust_table = pd.read_csv(tmp_path / "robust" / "pareto.csv")
    assert robust_row["min_share"] == robust_table["mc_feasible_share"].min()
    # the nominal front sampled alike: the payload's ±5 % moves each leg force by up to 5 %, so the sampled
    # 99.865 % quantile of the largest lies between its nominal value and 5 % above it
    low, high = nominal_row["mc_q_high_max_leg_force_kN"]
    nominal_low, nominal_high = nominal_row["nominal_max_leg_force_kN"]
    assert nominal_low < low <= 1.0501 * nominal_low and nominal_high < high <= 1.0501 * nominal_high


def test_a_robust_runs_report_shows_its_tolerances_verification_and_price(tmp_path):
    """The report's robust section: the measure and tolerances, the verification, and the figure of each design at
    its nominal, robust and sampled values — opened in Chromium like every report."""
    from test_report import CHROMIUM, assert_rendered

    from optim.cli import main

    shop = {"tolerances": "tolerances/qtt_shop.yaml", "verification": {"samples": 64, "seed": 1}}
    run = tmp_path / "robust"
    assert main(["run", "configs/qtt.yaml", "--out", str(run), "--quiet", "--set", "algorithm.pop_size=16",
                 "--set", "algorithm.termination.n_gen=4", "--set", f"robust={shop}"]) == 0
    out = tmp_path / "report"
    assert main(["report", str(run), "--out", str(out)]) == 0
    text = (out / "report.html").read_text(encoding="utf-8")
    assert "<h2>Robust design</h2>" in text and "t + 3·σ<sub>t</sub>" in text
    assert "payload_mass_kg</td><td>uniform</td><td>200</td>" in text  # ±5 % of 4000 kg
    assert "64 Monte Carlo samples of the tolerances per design" in text
    assert '"name":"nominal"' in text and '"name":"sampled 99.865 % quantile"' in text
    if CHROMIUM is not None:
        assert_rendered(out / "report.html", tmp_path, plots=4)  # front, robust, parallel, convergence
