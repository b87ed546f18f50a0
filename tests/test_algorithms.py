"""pymoo's population algorithms by name: NSGA-III, AGE-MOEA, SMS-EMOA and MOEA/D beside NSGA-II.

Each runs the three-objective QTT problem of ``configs/qtt_accuracy_nsga3.yaml`` (leg force, r.m.s.
position and rotation errors; RAA 23:095022 §5.1 with Schwab 1992) for a few generations of a small
population, through the one population path of :mod:`optim.solvers.moea`. docs/design.md §5:
``pareto.csv`` holds feasible, mutually non-dominated designs whose objectives are what the problem
evaluates for them; the same config and seed give the same bytes, and a killed run resumed from its
checkpoint ends with the same ``pareto.csv`` and ``history.csv``. §2 and §6: a bad algorithm setting
is one ``error:`` line with exit code 2, pinned here (and in ``tests/corpus/expected.yaml``).
Tolerances: rtol 1e-12 between the written objectives and a re-evaluation of the written designs
(the CSV holds every digit; the rest is the evaluation's own rounding, none).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import cli_error

from optim.assembly import assemble
from optim.cli import main
from optim.config import load_config
from optim.errors import ConfigError
from optim.pareto import non_dominated_mask, sense_signs

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "qtt_accuracy_nsga3.yaml"
HYBRID = ROOT / "configs" / "qtt_hybrid.yaml"
NUMBA = importlib.util.find_spec("numba") is not None

#: each new algorithm, small and short: 15 or 16 designs, 8–12 generations (well under a second each)
SETTINGS = {
    "nsga3": "{name: nsga3, reference_directions: {name: das-dennis, n_partitions: 4}, termination: {n_gen: 12}, "
             "checkpoint_every: 4}",
    "agemoea": "{name: agemoea, pop_size: 16, termination: {n_gen: 8}}",
    "smsemoa": "{name: smsemoa, pop_size: 16, termination: {n_gen: 8}}",
    "moead": "{name: moead, reference_directions: {name: das-dennis, n_partitions: 4}, n_neighbors: 5, "
             "termination: {n_gen: 8}}",
}
ALGORITHMS = [pytest.param(name, marks=pytest.mark.skipif(name == "agemoea" and not NUMBA,
                                                          reason="pymoo's AGE-MOEA needs numba"))
              for name in SETTINGS]


def run(out: Path, algorithm: str, *extra: str) -> Path:
    """``optim run`` in this process (the model is compiled once for the whole file)."""
    assert main(["run", str(CONFIG), "--out", str(out), "--quiet", "--set", f"algorithm={algorithm}", *extra]) == 0
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One run of each algorithm (agemoea only where numba is installed)."""
    base = tmp_path_factory.mktemp("algorithms")
    return {name: run(base / name, settings) for name, settings in SETTINGS.items() if name != "agemoea" or NUMBA}


@pytest.fixture(scope="module")
def problem():
    return assemble(CONFIG).problem


@pytest.mark.parametrize("name", ALGORITHMS)
def test_front_is_feasible_non_dominated_and_what_the_problem_evaluates(runs, problem, name):
    """pareto.csv: distinct, feasible, mutually non-dominated designs; objectives and constraints equal
    ``problem.evaluate`` on the written designs; one history row per generation; run.json completed."""
    out = runs[name]
    front = pd.read_csv(out / "pareto.csv")
    assert list(front.columns) == [*problem.variable_names, *problem.objective_names,
                                   *(f"g_{c}" for c in problem.constraint_names)]
    assert len(front) >= 3
    X = front[problem.variable_names].to_numpy()
    assert len(np.unique(X, axis=0)) == len(X)
    ev = problem.evaluate(X)
    F = front[problem.objective_names].to_numpy()
    np.testing.assert_allclose(F, ev.F, rtol=1e-12, atol=0)
    np.testing.assert_allclose(front[[f"g_{c}" for c in problem.constraint_names]].to_numpy(), ev.G,
                               rtol=1e-12, atol=1e-15)
    assert np.all(ev.feasible)
    assert np.all(non_dominated_mask(F * sense_signs([o.sense for o in problem.objectives])))
    history = pd.read_csv(out / "history.csv")
    n_gen = yaml.safe_load(SETTINGS[name])["termination"]["n_gen"]
    assert history["generation"].tolist() == list(range(1, n_gen + 1))
    assert np.all(np.isfinite(history["hypervolume"])) and history["hypervolume"].iloc[-1] > 0
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "completed" and info["front_size"] == len(front)
    resolved = yaml.safe_load((out / "config.yaml").read_text())["algorithm"]
    assert resolved["name"] == name


@pytest.mark.parametrize("name", ALGORITHMS)
def test_same_seed_gives_the_same_bytes(runs, tmp_path, name):
    """docs/design.md §5: same config + same seed → byte-identical pareto.csv (and history.csv)."""
    again = run(tmp_path / "again", SETTINGS[name])
    for file in ("pareto.csv", "history.csv"):
        assert (again / file).read_bytes() == (runs[name] / file).read_bytes(), file


def test_another_seed_gives_another_front(runs, tmp_path):
    other = run(tmp_path / "seed2", SETTINGS["nsga3"], "--seed", "2")
    assert (other / "pareto.csv").read_bytes() != (runs["nsga3"] / "pareto.csv").read_bytes()


def test_reference_directions_set_the_population(runs):
    """NSGA-III and MOEA/D hold one design per direction: C(4 + 2, 2) = 15 for 3 objectives and 4 partitions."""
    for name in ("nsga3", "moead"):
        info = json.loads((runs[name] / "run.json").read_text())
        assert info["reference_directions"] == 15
        first = pd.read_csv(runs[name] / "history.csv")["evaluations"].iloc[0]
        assert first == 15


def test_energy_directions_run(tmp_path):
    """Riesz s-energy directions: any number of them (here 6 for 3 objectives), one design each."""
    out = run(tmp_path / "energy", "{name: nsga3, reference_directions: {name: energy, n_points: 6}, "
                                   "termination: {n_gen: 4}}")
    assert json.loads((out / "run.json").read_text())["reference_directions"] == 6
    assert pd.read_csv(out / "history.csv")["evaluations"].tolist() == [6, 12, 18, 24]


# ------------------------------------------------------------------------------------------------
# kill and resume (tests/test_resume.py injects the kills the same way)


def optim(*args: str, kill_at: str | None = None) -> subprocess.CompletedProcess:
    """`python -m optim …` in a child process, optionally SIGKILLed at a stage (optim.checkpoint.inject_fault)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("_OPTIM") and k != "OPTIM_KILL_AT"}
    if kill_at:
        env["OPTIM_KILL_AT"] = kill_at
    return subprocess.run([sys.executable, "-m", "optim", *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=300)


@pytest.mark.parametrize("stage", [
    "after_checkpoint:2",   # right after the second checkpoint (generation 8 of 12)
    "mid_generation:7",     # inside generation 7, between two checkpoints (4 and 8)
])
def test_nsga3_killed_and_resumed_ends_with_the_same_front(runs, tmp_path, stage):
    """SIGKILL, `run --resume`: pareto.csv and history.csv byte-identical to the uninterrupted run (which ran in
    this process: the front does not depend on the process either)."""
    out = tmp_path / "run"
    killed = optim("run", str(CONFIG), "--out", str(out), "--quiet", "--set", f"algorithm={SETTINGS['nsga3']}",
                   kill_at=stage)
    assert killed.returncode == -9
    assert not (out / "run.json").exists() and (out / "checkpoint.pkl").exists()
    resumed = optim("run", "--resume", str(out), "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    for file in ("pareto.csv", "history.csv"):
        assert (out / file).read_bytes() == (runs["nsga3"] / file).read_bytes(), file
    info = json.loads((out / "run.json").read_text())
    assert info["resumed_from_generation"] == 8 if stage.startswith("after") else 4
    assert not (out / "checkpoint.pkl").exists()


# ------------------------------------------------------------------------------------------------
# the hybrid from another start


def test_hybrid_polishes_an_nsga3_front(tmp_path):
    """``algorithm: {name: hybrid, start: {name: nsga3, …}}``: NSGA-III's front, then IPOPT from each point
    (3 iterations each: the wiring is tested here, the polishing itself in tests/test_nlp.py); the polished
    hypervolume is at least NSGA-III's, and the resolved config holds the population settings once, in start."""
    algorithm = ("{name: hybrid, start: {name: nsga3, reference_directions: {name: das-dennis, n_partitions: 5}, "
                 "termination: {n_gen: 6}}, polish: {max_iter: 3}}")
    out = tmp_path / "hybrid"
    assert main(["run", str(HYBRID), "--out", str(out), "--quiet", "--set", f"algorithm={algorithm}",
                 "--seed", "4"]) == 0
    info = json.loads((out / "run.json").read_text())
    assert info["message"].startswith("NSGA-III front of ")
    assert info["hypervolume_polished"] >= info["hypervolume_nsga3"]
    assert len(pd.read_csv(out / "polish.csv")) == 2 * info["front_size_nsga3"]
    resolved = yaml.safe_load((out / "config.yaml").read_text())["algorithm"]
    assert list(resolved) == ["name", "start", "polish"]
    assert resolved["start"]["seed"] == 4 and info["seed"] == 4  # --seed reaches the start algorithm
    assert load_config(out / "config.yaml").config.algorithm.start.seed == 4


def test_hybrid_without_start_is_nsga2_as_before():
    """The hybrid's NSGA-II keys at the top level (configs/qtt_hybrid.yaml) keep meaning what they did."""
    settings = load_config(HYBRID).config.algorithm
    assert settings.start is None
    start = settings.start_settings()
    assert start.name == "nsga2" and start.pop_size == 40 and start.termination.n_gen == 100
    assert "start" not in settings.model_dump()


# ------------------------------------------------------------------------------------------------
# bad settings: one line, exit code 2


BAD = [
    pytest.param(["algorithm={name: nsga3, ref_dirs: {name: das-dennis, n_partitions: 12}}"],
                 "--set algorithm={name: nsga3, ref_dirs: {name: das-dennis, n_partitions: 12}} (on {file}): "
                 "algorithm.ref_dirs: unknown key (expected one of: checkpoint_every, crossover, "
                 "eliminate_duplicates, mutation, n_offsprings, name, pop_size, reference_directions, seed, "
                 "termination)", id="nsga3-unknown-key"),
    pytest.param(["algorithm.reference_directions.n_partitions=0"],
                 "--set algorithm.reference_directions.n_partitions=0 (on {file}): "
                 "algorithm.reference_directions.n_partitions: got 0, expected a number greater than or equal to 1",
                 id="n-partitions-zero"),
    pytest.param(["algorithm.reference_directions.n_partitions=1"],
                 "--set algorithm.reference_directions.n_partitions=1 (on {file}): "
                 "algorithm.reference_directions.n_partitions: got 1, expected at least 4 directions, the smallest "
                 "population; it gives 3 for 3 objectives", id="n-partitions-too-few-directions"),
    pytest.param(["algorithm.reference_directions.n_partitions=200"],
                 "--set algorithm.reference_directions.n_partitions=200 (on {file}): "
                 "algorithm.reference_directions.n_partitions: got 200, expected at most 10000 directions; it gives "
                 "20301 for 3 objectives", id="n-partitions-too-many-directions"),
    pytest.param(["algorithm.pop_size=50"],
                 "--set algorithm.pop_size=50 (on {file}): algorithm.pop_size: got 50, expected at least the 91 "
                 "reference directions (das-dennis, n_partitions 12, 3 objectives), or null for one design per "
                 "direction", id="pop-size-below-directions"),
    pytest.param(["algorithm.reference_directions={name: energy, n_partitions: 12}"],
                 "--set algorithm.reference_directions={name: energy, n_partitions: 12} (on {file}): "
                 "algorithm.reference_directions.n_partitions: got 12, expected n_points with energy directions "
                 "(n_partitions is for das-dennis)", id="energy-with-n-partitions"),
    pytest.param(["algorithm.reference_directions={name: uniform, n_partitions: 12}"],
                 "--set algorithm.reference_directions={name: uniform, n_partitions: 12} (on {file}): "
                 "algorithm.reference_directions.name: got 'uniform', expected 'das-dennis' or 'energy'",
                 id="directions-unknown"),
    pytest.param(["algorithm={name: moead, n_neighbors: 100}"],
                 "--set algorithm={name: moead, n_neighbors: 100} (on {file}): algorithm.n_neighbors: got 100, "
                 "expected at most the 91 reference directions (das-dennis, n_partitions 12, 3 objectives)",
                 id="moead-more-neighbours-than-directions"),
    pytest.param(["algorithm={name: moead, pop_size: 91}"],
                 "--set algorithm={name: moead, pop_size: 91} (on {file}): algorithm.pop_size: unknown key "
                 "(expected one of: checkpoint_every, crossover, decomposition, mutation, n_neighbors, name, "
                 "prob_neighbor_mating, reference_directions, seed, termination)", id="moead-pop-size"),
    pytest.param(["algorithm={name: moead, prob_neighbor_mating: 1.5}"],
                 "--set algorithm={name: moead, prob_neighbor_mating: 1.5} (on {file}): "
                 "algorithm.prob_neighbor_mating: got 1.5, expected a number less than or equal to 1",
                 id="moead-mating-probability"),
    pytest.param(["algorithm={name: moead, decomposition: chebyshev}"],
                 "--set algorithm={name: moead, decomposition: chebyshev} (on {file}): algorithm.decomposition: "
                 "got 'chebyshev', expected 'auto', 'tchebicheff', 'pbi' or 'weighted-sum'",
                 id="moead-decomposition"),
    pytest.param(["algorithm={name: smsemoa, normalise: false}"],
                 "--set algorithm={name: smsemoa, normalise: false} (on {file}): algorithm.normalise: unknown key; "
                 "did you mean 'normalize'?", id="smsemoa-misspelt-key"),
    pytest.param(["problem.objectives=[max_leg_force_kN]"],
                 "{file}: algorithm.name: got 'nsga3', expected an algorithm without reference directions for "
                 "1 objective, e.g. 'nsga2'", id="nsga3-one-objective"),
    pytest.param(["algorithm={name: hybrid, start: {name: nsga3}, pop_size: 40}"],
                 "--set algorithm={name: hybrid, start: {name: nsga3}, pop_size: 40} (on {file}): algorithm.pop_size: "
                 "got 40, expected it inside algorithm.start, with the other settings of the algorithm the hybrid "
                 "starts from", id="hybrid-start-and-top-level-key"),
    pytest.param(["algorithm={name: hybrid, start: {name: nlp}}"],
                 "--set algorithm={name: hybrid, start: {name: nlp}} (on {file}): algorithm.start.name: got 'nlp', "
                 "expected one of 'nsga2', 'nsga3', 'agemoea', 'smsemoa' or 'moead'", id="hybrid-start-nlp"),
    pytest.param(["algorithm={name: hybrid, start: {name: nsga3, pop_size: 20}}"],
                 "--set algorithm={name: hybrid, start: {name: nsga3, pop_size: 20}} (on {file}): "
                 "algorithm.start.pop_size: got 20, expected at least the 91 reference directions (das-dennis, "
                 "n_partitions 12, 3 objectives), or null for one design per direction", id="hybrid-start-checked"),
]


@pytest.mark.parametrize(("overrides", "message"), BAD)
def test_bad_setting_is_one_line(capsys, overrides, message):
    argv = ["evaluate", str(CONFIG)]
    for item in overrides:
        argv += ["--set", item]
    assert cli_error(capsys, argv) == message.replace("{file}", str(CONFIG))


def test_agemoea_without_numba_is_refused(capsys, monkeypatch):
    """pymoo's AGE-MOEA is compiled with numba, which the project does not require: say so before any run."""
    monkeypatch.setattr("optim.solver_settings.installed", lambda package: package != "numba")
    assert cli_error(capsys, ["evaluate", str(CONFIG), "--set", "algorithm={name: agemoea}"]) == (
        f"--set algorithm={{name: agemoea}} (on {CONFIG}): algorithm.name: got 'agemoea', expected the package "
        "numba installed, which pymoo's AGE-MOEA needs: pip install 'radiotelescope-optim[agemoea]' "
        "(or another algorithm)")


def test_a_problems_own_objectives_are_checked_when_the_solver_starts(capsys, tmp_path):
    """With ``problem.objectives: null`` the config does not know how many there are; the solver refuses the
    settings before the first generation, with the same message (QTT's default is 2 objectives: 13 directions)."""
    argv = ["run", str(CONFIG), "--out", str(tmp_path / "run"), "--quiet", "--set", "problem.objectives=null",
            "--set", "algorithm.pop_size=10"]
    assert cli_error(capsys, argv) == (
        f"{CONFIG}: algorithm.pop_size: got 10, expected at least the 13 reference directions (das-dennis, "
        "n_partitions 12, 2 objectives), or null for one design per direction")


def test_settings_that_do_not_fit_the_problems_own_objectives_are_refused_at_assembly(tmp_path):
    """With `problem.objectives` left to the problem's defaults the config cannot check the directions; assembly
    does, before any run directory exists."""
    from optim.assembly import assemble

    algorithm = "algorithm={name: moead, n_neighbors: 10, reference_directions: {name: das-dennis, n_partitions: 3}}"
    with pytest.raises(ConfigError) as info:
        assemble(ROOT / "configs" / "qtt.yaml", ["problem.objectives=null", algorithm])
    config = ROOT / "configs" / "qtt.yaml"
    assert info.value.message.startswith(f"{config}: algorithm.n_neighbors: got 10, expected at most")


@pytest.mark.parametrize("feasible_share", [0.0, 0.3, 1.0])
def test_survival_on_arrays_keeps_the_survivors_pymoo_keeps(feasible_share):
    """RankAndCrowdingOnArrays against pymoo's RankAndCrowding: the same survivors, in the same order, from
    populations with feasible and infeasible designs (ties in violation and in objectives among them)."""
    from pymoo.core.population import Population
    from pymoo.core.problem import Problem as PymooProblem
    from pymoo.operators.survival.rank_and_crowding import RankAndCrowding

    from optim.solvers.survival import RankAndCrowdingOnArrays

    rng = np.random.default_rng(7)
    problem = PymooProblem(n_var=2, n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)
    for trial in range(20):
        n = 60
        F = np.round(rng.random((n, 2)), 1)  # coarse: equal objectives and crowding ties
        G = np.where(rng.random(n) < feasible_share, -1.0, np.round(rng.random(n), 1) + 0.1)[:, None]
        pop = Population.new(X=rng.random((n, 2)), F=F, G=G)
        for individual in pop:
            individual.evaluated = {"F", "G", "CV"}
        ours = RankAndCrowdingOnArrays().do(problem, pop, n_survive=30, random_state=np.random.default_rng(trial),
                                            return_indices=True)
        theirs = RankAndCrowding().do(problem, pop, n_survive=30, random_state=np.random.default_rng(trial),
                                      return_indices=True)
        assert ours == theirs


def test_a_population_interrupted_while_its_first_evaluation_runs_gives_an_empty_front():
    """SIGTERM while SMS-EMOA evaluated its first population (about 1.3 s into a short run) left pymoo's population
    with designs but no objectives yet: the final designs then read a one-dimensional F and raised AxisError, so the
    run left no run.json. Such a population has no front: an empty one, as before the first generation."""
    from types import SimpleNamespace

    from pymoo.core.population import Population

    from optim.solvers.moea import _final_designs

    problem = assemble(CONFIG, []).problem
    unevaluated = Population.new("X", np.tile(problem.xl, (4, 1)))
    assert _final_designs(problem, SimpleNamespace(pop=unevaluated)).shape == (0, problem.n_var)


@pytest.mark.parametrize("name", ["tnk", "zdt1"])
def test_the_array_tournament_and_evaluator_are_pymoos_to_the_bit(name):
    """NSGA-II with optim.solvers.arrays' evaluator and tournament ends with pymoo's own final population, bit for
    bit, on a constrained problem (TNK: infeasible pairs and violation ties) and an unconstrained one (ZDT1: crowding
    ties at the extremes, drawn from the generator) — the same draws in the same order."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.operators.selection.tournament import TournamentSelection
    from pymoo.optimize import minimize
    from pymoo.problems import get_problem

    from optim.solvers.arrays import ArrayEvaluator, binary_tournament

    problem = get_problem(name)
    runs = []
    for arrays in (False, True):
        extra = {"selection": TournamentSelection(func_comp=binary_tournament), "evaluator": ArrayEvaluator()} \
            if arrays else {}
        found = minimize(problem, NSGA2(pop_size=40, **extra), ("n_gen", 30), seed=3)
        runs.append(found.algorithm.pop)
    pymoo_pop, array_pop = runs
    for key in ("X", "F", "CV"):
        assert np.array_equal(pymoo_pop.get(key), array_pop.get(key)), key
    assert np.array_equal(pymoo_pop.get("crowding"), array_pop.get("crowding"))


class _GridRounding:
    """A repair onto a coarse grid (``steps`` intervals per variable), so that mating makes many duplicates."""

    def __new__(cls, steps: int):
        from pymoo.core.repair import Repair

        class GridRounding(Repair):
            def _do(self, problem, X, **kwargs):
                return np.round(X * steps) / steps

        return GridRounding()


@pytest.mark.parametrize("name, n_offsprings, eliminate, steps, pop_size", [
    ("tnk", None, True, None, 40),   # constrained: infeasible designs, violation ties in the tournament
    ("zdt1", None, True, None, 40),  # unconstrained: crowding ties at the extremes
    ("bnh", 7, True, None, 40),      # an odd offspring count: the last mating's second child dropped
    ("tnk", None, False, None, 40),  # no duplicate elimination
    ("zdt1", None, True, 4, 30),     # a coarse grid: duplicates, several matings per generation
    ("zdt1", None, True, 1, 8),      # 8 designs in all: no new offspring after 100 matings, the run stops
])
def test_array_nsga2_is_pymoos_nsga2_to_the_bit(name, n_offsprings, eliminate, steps, pop_size):
    """ArrayNSGA2 (the population as arrays) against pymoo's own NSGA2 with pymoo's own operators — its
    binary_tournament, RankAndCrowding, Evaluator and duplicate elimination: the same final population (designs,
    objectives, violations, crowding), the same optimum, the same evaluation count and the same generator state,
    bit for bit, through duplicates, repair, odd offspring counts and a mating that finds nothing new."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.duplicate import DefaultDuplicateElimination
    from pymoo.operators.selection.tournament import TournamentSelection
    from pymoo.optimize import minimize
    from pymoo.problems import get_problem

    from optim.solvers.arrays import ArrayEvaluator, binary_tournament, design_rows
    from optim.solvers.nsga2_arrays import ArrayNSGA2
    from optim.solvers.survival import RankAndCrowdingOnArrays

    problem = get_problem(name, n_var=3) if name == "zdt1" else get_problem(name)
    common = {"pop_size": pop_size, **({"n_offsprings": n_offsprings} if n_offsprings else {}),
              **({"repair": _GridRounding(steps)} if steps else {})}
    theirs = NSGA2(eliminate_duplicates=eliminate, **common)
    ours = ArrayNSGA2(selection=TournamentSelection(func_comp=binary_tournament), survival=RankAndCrowdingOnArrays(),
                      evaluator=ArrayEvaluator(),
                      eliminate_duplicates=DefaultDuplicateElimination(func=design_rows) if eliminate else False,
                      **common)
    runs = [minimize(problem, algorithm, ("n_gen", 60), seed=3).algorithm for algorithm in (theirs, ours)]
    for key in ("X", "F", "CV"):
        assert np.array_equal(runs[0].pop.get(key), runs[1].pop.get(key)), key
    crowding = [np.array(run.pop.get("crowding"), dtype=float) for run in runs]
    assert np.array_equal(*crowding, equal_nan=True)
    assert np.array_equal(runs[0].opt.get("X"), runs[1].opt.get("X"))
    assert runs[0].evaluator.n_eval == runs[1].evaluator.n_eval
    assert runs[0].n_gen == runs[1].n_gen
    assert runs[0].random_state.bit_generator.state == runs[1].random_state.bit_generator.state
    if pop_size == 8:  # the case meant to exhaust the grid did: pymoo stopped before its 60 generations
        assert runs[1].n_gen < 60


def test_array_nsga2_refuses_operators_it_does_not_reproduce():
    """ArrayNSGA2 reproduces pymoo's NSGA-II with the operators build_algorithm gives it; pymoo's own tournament
    (another function) is refused when the run is set up, not run differently."""
    from pymoo.problems import get_problem

    from optim.solvers.nsga2_arrays import ArrayNSGA2

    with pytest.raises(ValueError, match="ArrayNSGA2 runs the operators"):
        ArrayNSGA2(pop_size=10).setup(get_problem("zdt1"), termination=("n_gen", 2), seed=1)


def test_array_nsga2_pickled_mid_run_continues_as_the_uninterrupted_run():
    """A checkpoint pickles ArrayNSGA2's arrays, not pymoo's individuals: the copy, unpickled after 20 generations
    and run on, ends with the uninterrupted run's population."""
    import pickle

    from pymoo.problems import get_problem

    from optim.solver_settings import NSGA2Settings
    from optim.solvers.moea import build_algorithm

    problem = get_problem("tnk")
    settings = NSGA2Settings(name="nsga2", pop_size=30)
    runs = []
    for pickled in (False, True):
        algorithm = build_algorithm(settings, 2)
        algorithm.setup(problem, termination=("n_gen", 40), seed=5)
        for _ in range(20):
            algorithm.next()
        if pickled:
            state = pickle.dumps(algorithm)
            assert b"pymoo.core.individual" not in state
            algorithm = pickle.loads(state)
        while algorithm.has_next():
            algorithm.next()
        runs.append(algorithm.pop)
    for key in ("X", "F", "CV"):
        assert np.array_equal(runs[0].get(key), runs[1].get(key)), key
