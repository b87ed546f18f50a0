"""``optim bench``: how fast the model evaluation is, measured against its baselines in one process.

Every figure is a ratio of two timings taken here and now (medians of several repeats), never a
pass/fail threshold:

- the batch path (``Problem.evaluate`` on a population: for a :class:`~optim.problem.ModelProblem`
  its point function compiled to C, mapped over all design × point pairs through zero-copy
  buffers, aggregated in numpy);
- the elementwise baseline (:func:`elementwise_objectives`), derived from the model itself for
  every ModelProblem alike: the *uncompiled* point function (CasADi's virtual machine) called once
  per design and operating point from a Python loop, its outputs stacked and handed to the same
  terms and aggregation — what a user of the same model gets without the project's batching. A
  problem without a point function is timed against ``Problem.evaluate`` called once per design;
- the compiled reference: :attr:`~optim.problem.ModelProblem.batch_function` over the pairs and
  nothing else — the floor the batch path stands on;
- QTT's 2-norm condition number κ₂ in the compiled model against ``numpy.linalg.svd`` of the
  same Jacobians (:func:`bench_kappa`), alone and as the whole evaluation of force + κ₂;
- with the full bench, the end-to-end split of a default QTT run (the packaged example qtt.yaml,
  Table 3 as reference design), how the cost grows with the population and the workspace sampling, with
  peak resident memory (a fresh process each), and the packaged 6-case sweep with 1 and 2 workers, typed as
  a user types it, beside the machine's own scaling from one core to two (:func:`bench_sweeps`).

The vectorised plain-numpy QTT peer (:mod:`optim.peer`, what a competent pymoo user writes) ships
with the package and is timed here against the batch path and the default run; the per-design,
per-pose numpy loop lives with the repository's benchmarks (``benchmarks/qtt_numpy_peer.py``): this
module reads no file of the repository but the example configs that ship with the package
(:mod:`optim.examples`), so it runs the same from an installed package.
"""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from optim.ops import NUMPY
from optim.problem import ModelProblem, Problem
from optim.timing import PairedRatio, busy_warning, cores, load_average, median_time, paired_timings, speed_text

#: design × point pairs the elementwise baseline is timed over (at least one design)
LOOP_PAIRS = 1000


def random_designs(problem: Problem, n: int, seed: int = 0) -> NDArray[np.float64]:
    rng = np.random.default_rng(seed)
    return problem.xl + rng.random((n, problem.n_var)) * (problem.xu - problem.xl)


# -------------------------------------------------------------------------------------------------
# the elementwise baseline, derived from the model


def elementwise_raw(problem: ModelProblem, X: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
    """The point function's outputs by name, one uncompiled call per design and operating point.

    A Python loop over designs and, inside it, over :meth:`~optim.problem.ModelProblem.operating_points`,
    each pair a call of :attr:`~optim.problem.ModelProblem.point_function` (CasADi's virtual
    machine, DM in and out); the outputs are stacked design-major and laid out as
    :meth:`~optim.problem.ModelProblem.evaluate_points` lays them, (n, M[, r[, c]]).
    """
    import casadi as ca

    function = problem.point_function
    designs = np.atleast_2d(problem.design_inputs(problem.named(X), NUMPY))
    points = np.asarray(problem.operating_points(), dtype=float)
    shared = [ca.DM(value) for value in problem.shared_inputs()]
    stacked: list[list[NDArray[np.float64]]] = [[] for _ in range(function.n_out())]
    for design in designs:
        for point in points:
            outputs = function.call([ca.DM(design), ca.DM(point), *shared])
            for store, value in zip(stacked, outputs, strict=True):
                store.append(np.array(value, dtype=float).reshape(value.size1(), value.size2()))
    return problem.outputs_by_name([np.stack(store) for store in stacked], len(designs))


def elementwise_evaluate(problem: ModelProblem, X: NDArray[np.float64]
                         ) -> tuple[dict[str, NDArray[np.float64]], dict[str, NDArray[np.float64]]]:
    """Every objective and constraint by name from :func:`elementwise_raw`, through the problem's own terms."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    return problem.values_from_outputs(elementwise_raw(problem, X), problem.named(X), len(X))


def elementwise_objectives(problem: ModelProblem, X: NDArray[np.float64]) -> NDArray[np.float64]:
    """The active objectives (n, n_obj) by the elementwise baseline; equal to ``problem.evaluate(X).F``."""
    objectives, _ = elementwise_evaluate(problem, X)
    return np.column_stack([np.asarray(objectives[name], dtype=float) for name in problem.objective_names])


# -------------------------------------------------------------------------------------------------
# one problem: batch path, baseline, compiled reference


def points_per_design(problem: Problem) -> int:
    """Operating points each design is evaluated at: those of a ModelProblem, 1 otherwise."""
    return len(problem.operating_points()) if isinstance(problem, ModelProblem) else 1


def bench_problem(name: str, problem: Problem, n_designs: int = 100) -> list[str]:
    """Lines for one problem: batch throughput, the elementwise baseline and the compiled reference, per design-point,
    in alternating rounds (:func:`optim.timing.paired_timings`)."""
    X = random_designs(problem, n_designs)
    m = points_per_design(problem)
    pairs = n_designs * m
    actions: dict[str, Callable[[], object]] = {"batch": lambda: problem.evaluate(X)}
    if isinstance(problem, ModelProblem):
        small = X[:max(1, min(3, LOOP_PAIRS // m))]
        actions["loop"] = lambda: elementwise_objectives(problem, small)
        label = "batch vs VM call per design, point"
        inputs = problem.pair_inputs(problem.named(X))
        actions["floor"] = lambda: problem.batch_function(*inputs)
    else:
        small = X[:20]
        actions["loop"] = lambda: [problem.evaluate(row[None, :]) for row in small]
        label = "batch vs Problem.evaluate per design"
    times = paired_timings(actions, rounds=3, repeats=3)
    per_pair = {"batch": pairs, "loop": len(small) * (m if isinstance(problem, ModelProblem) else 1), "floor": pairs}
    times = {key: [t / per_pair[key] for t in values] for key, values in times.items()}
    batch = statistics.median(times["batch"])
    unit = "design-points/s" if m > 1 else "designs/s"
    lines = [f"{name:<14} {'batch path':<36} {1 / batch:>10,.0f} {unit} ({batch * 1e6:.2f} µs each, {m} points per "
             "design)",
             f"{name:<14} {label:<36} {PairedRatio.of(times, 'batch', 'loop').text(10, 1)}"]
    if "floor" in times:
        floor = PairedRatio.of(times, "batch", "floor")
        lines.append(f"{name:<14} {'batch vs compiled map (floor)':<36} {floor.text(10)}; "
                     f"{floor.baseline * 1e6:.2f} µs per design-point in the model itself")
    return lines


def bench_kappa(n_designs: int = 100) -> list[str]:
    """QTT's κ₂ computed in the compiled model against the batched numpy SVD it replaced, in this run.

    Per design-pose: the model with κ₂ minus the model without it, against ``condition_numbers``
    (``numpy.linalg.svd``) of the Jacobians the model returns; and ``Problem.evaluate`` of the
    default objectives (force + κ₂) against the former path — the model without κ₂, its terms,
    then the SVD. Alternating rounds, so that the machine's load falls on all alike.
    """
    from optim.problems.platform import condition_numbers
    from optim.problems.qtt import QTTDimensionalProblem

    with_kappa = QTTDimensionalProblem()
    without = QTTDimensionalProblem(objectives=["max_leg_force_kN", "max_condition_number_frobenius"])
    X = random_designs(with_kappa, n_designs)
    named = with_kappa.named(X)
    inputs = with_kappa.pair_inputs(named)
    pairs = len(inputs[0])
    raw = without.evaluate_points(named)

    def svd_path() -> None:
        outputs = without.evaluate_points(named)
        without.values_from_outputs(outputs, named, n_designs)
        condition_numbers(outputs["J_h"])

    times = paired_timings({"model with": lambda: with_kappa.batch_function(*inputs),
                            "model without": lambda: without.batch_function(*inputs),
                            "svd": lambda: condition_numbers(raw["J_h"]),
                            "evaluate": lambda: with_kappa.evaluate(X), "svd path": svd_path})
    times["in model"] = [max(a - b, 1e-12) for a, b in zip(times["model with"], times["model without"], strict=True)]
    rows = {"in the compiled model vs numpy SVD": PairedRatio.of(times, "in model", "svd"),
            "evaluate force + κ₂ vs SVD path": PairedRatio.of(times, "evaluate", "svd path")}
    return [f"{'qtt κ₂':<14} {label:<36} {ratio.text(10)}; {ratio.measured / pairs * 1e6:.2f} µs against "
            f"{ratio.baseline / pairs * 1e6:.2f} µs per design-pose" for label, ratio in rows.items()]


def bench_robust(n_designs: int = 100) -> list[str]:
    """Robust against nominal evaluation of a QTT population with the shop tolerances (issue 29: at most 4×).

    Beside the whole evaluation, the compiled spread function alone (the nominal outputs with every term's spread,
    forward and reverse sweeps, :mod:`optim.problem.robust`) against the compiled model alone, and the Monte Carlo
    verification per design.
    """
    from optim.assembly import build_problem, robust_counterpart
    from optim.batch import expand_pairs
    from optim.config import load_config
    from optim.examples import example_path

    loaded = load_config(example_path("qtt_robust.yaml"))
    robust = robust_counterpart(loaded, build_problem(loaded))
    nominal = robust.nominal_problem
    model = robust.robust_model
    X = random_designs(nominal, n_designs)
    named = nominal.named(X)
    inputs = nominal.pair_inputs(named)
    pairs = [*expand_pairs(model.z_of(named), model.points), model.spec.scales()]
    times = paired_timings({"nominal": lambda: nominal.evaluate(X), "robust": lambda: robust.evaluate(X),
                            "model": lambda: nominal.batch_function(*inputs), "spreads": lambda: model.batch(*pairs)})
    evaluation = PairedRatio.of(times, "robust", "nominal")
    front = X[:4]
    verify_s = median_time(lambda: model.verify(front), repeats=1) / len(front)
    directions = len(model.positions)
    return [
        f"robust qtt     {'robust vs nominal evaluation':<36} {evaluation.text(10)}; {evaluation.measured * 1e3:.1f} "
        f"against {evaluation.baseline * 1e3:.1f} ms per population of {n_designs}, {directions} toleranced inputs "
        "(issue 29's target: at most 4× slower)",
        f"robust qtt     {'spreads vs model, compiled alone':<36} {PairedRatio.of(times, 'spreads', 'model').text(10)}",
        f"robust qtt     {'verification per front design':<36} {verify_s:>8.3f} s "
        f"({model.spec.samples} samples × {len(model.points)} poses)",
    ]


def bench_peer(n_designs: int = 100) -> list[str]:
    """The batch path against the honest baseline (:mod:`optim.peer`: a vectorised numpy pymoo Problem of the same
    QTT objectives, numpy SVD for κ₂) on one population, in alternating rounds of blocks of calls (numpy's BLAS
    threads keep spinning after the peer's calls and would take the second thread's core from calls interleaved
    one by one: 9.8 against 7.8 ms here)."""
    from optim.peer import QTTPeerProblem
    from optim.problems.qtt import QTTDimensionalProblem

    problem = QTTDimensionalProblem()
    peer = QTTPeerProblem(problem)
    X = random_designs(problem, n_designs)
    ratio = PairedRatio.of(paired_timings({"project": lambda: problem.evaluate(X), "peer": lambda: peer.evaluate(X)}),
                           "project", "peer")
    return [f"{'qtt':<14} {'batch vs vectorised numpy peer':<36} {ratio.text(10)}; {ratio.measured * 1e3:.1f} ms "
            f"against {ratio.baseline * 1e3:.1f} ms per population of {n_designs}"]


# -------------------------------------------------------------------------------------------------
# end to end (QTT, the packaged example qtt.yaml)


def qtt_run_config(output_root: str | Path) -> dict[str, Any]:
    """The default QTT run as a config mapping: the packaged example qtt.yaml (the problem's defaults, Table 3
    as reference design, NSGA-II 100 × 200 generations, seed 1), writing under ``output_root``."""
    raw = example_config("qtt.yaml")
    return {**raw, "output": {**(raw.get("output") or {}), "root": str(output_root)}}


def example_config(name: str, **replace: Any) -> dict[str, Any]:
    """The packaged example ``name`` as a config mapping, with top-level sections replaced (e.g. ``algorithm``)."""
    from optim.config import read_yaml
    from optim.examples import example_path

    return {**read_yaml(example_path(name).read_text(encoding="utf-8")), **replace}


def bench_solvers() -> list[str]:
    """Time to front on force + Frobenius κ (the problem and hypervolume bounds of qtt_hybrid.yaml and qtt_nlp.yaml):
    NSGA-II 100 × 800 generations, the hybrid and the NLP as their packaged configs set them.

    Each is solved once in this process, after a small hybrid that builds IPOPT's compiled
    derivatives if they are not cached yet (the hybrid and the NLP share them); the wall time of
    each solve and the hypervolume of its front under the configs' bounds are reported, and the
    hybrid's and the NLP's time against NSGA-II's.
    """
    from optim.assembly import assemble_loaded
    from optim.config import validate_config
    from optim.indicators import bounded_hypervolume
    from optim.pareto import to_minimisation
    from optim.runner import run_in_memory

    hybrid = example_config("qtt_hybrid.yaml")
    runs = {
        "NSGA-II 100 × 800 gen": example_config("qtt_hybrid.yaml", algorithm={
            "name": "nsga2", "pop_size": 100, "termination": {"n_gen": 800}, "seed": 1}),
        "hybrid (qtt_hybrid.yaml)": hybrid,
        "NLP (qtt_nlp.yaml)": example_config("qtt_nlp.yaml"),
    }
    warm_up = {**hybrid, "algorithm": {**hybrid["algorithm"], "pop_size": 10, "termination": {"n_gen": 2},
                                       "polish_points": 1}}
    run_in_memory(assemble_loaded(validate_config(warm_up, "<bench warm-up>")))
    walls, volumes = {}, {}
    for label, raw in runs.items():
        loaded = assemble_loaded(validate_config(raw, f"<bench {label}>"))
        start = time.perf_counter()
        result, _, _ = run_in_memory(loaded)
        walls[label] = time.perf_counter() - start
        ideal, nadir = loaded.problem.minimised_hypervolume_bounds()
        volumes[label] = bounded_hypervolume(to_minimisation(result.F, [o.sense for o in loaded.problem.objectives]),
                                             ideal, nadir)
    baseline = "NSGA-II 100 × 800 gen"
    lines = []
    for label in runs:
        against = "" if label == baseline else f"; {speed_text(walls[label], walls[baseline])} than NSGA-II"
        lines.append(f"solvers qtt    {label:<28} {walls[label]:>6.1f} s, hypervolume {volumes[label]:.4f}{against}")
    return lines


def bench_scaling() -> list[str]:
    """Time per design-pose and peak memory as the work grows (QTT): the workspace's poses 1×, 7.4× and 31× (corners,
    then the grid sampling with 3 and 4 points per axis, bracketing issue 31's 16×), the population 1× and 4× —
    alternating rounds, each case's time per design-pose against the 1× case's; peak memory of a fresh process."""
    from optim.problems.qtt import QTTDimensionalProblem

    cases = {"corners": ({"sampling": "corners"}, 100), "grid 3^5": ({"sampling": "grid", "points_per_axis": 3}, 100),
             "grid 4^5": ({"sampling": "grid", "points_per_axis": 4}, 100), "pop 400": ({"sampling": "corners"}, 400)}
    problems = {label: QTTDimensionalProblem({"workspace": workspace}) for label, (workspace, _) in cases.items()}
    designs = {label: random_designs(problems[label], n) for label, (_, n) in cases.items()}
    pairs = {label: n * points_per_design(problems[label]) for label, (_, n) in cases.items()}
    times = paired_timings({label: (lambda p=problems[label], X=designs[label]: p.evaluate(X)) for label in cases},
                           rounds=3, repeats=3)
    per_pair = {label: [t / pairs[label] for t in values] for label, values in times.items()}
    memory = {label: peak_rss_mib(workspace, n) for label, (workspace, n) in cases.items()}
    lines = []
    for label, (_, n) in cases.items():
        m = points_per_design(problems[label])
        ratio = PairedRatio.of(per_pair, label, "corners")
        against = "the 1× case" if label == "corners" else f"{ratio.text(0)} than 1×"
        lines.append(f"scaling        pop {n:>4} × {m:>4} poses ({label:<8}) "
                     f"{statistics.median(per_pair[label]) * 1e6:6.2f} µs per design-pose, {against}; "
                     f"peak RSS {memory[label]:,.0f} MiB")
    return lines


def peak_rss_mib(workspace: Mapping[str, object], n_designs: int = 100) -> float:
    """Peak resident memory [MiB] of a fresh process that builds QTT with ``workspace`` and evaluates one population:
    what the operating system counts, interpreter and libraries included.

    Linux's ``VmHWM`` of the process (/proc/self/status); elsewhere ``getrusage``'s ``ru_maxrss``, which
    Linux carries over from the parent through fork and exec, so that it would report the bench's own
    size once that is larger."""
    import subprocess
    import sys

    code = ("import resource, sys, json; from optim.problems.qtt import QTTDimensionalProblem; "
            "from optim.bench import random_designs; "
            "p = QTTDimensionalProblem({'workspace': json.loads(sys.argv[1])}); "
            f"p.evaluate(random_designs(p, {n_designs})); "
            "status = open('/proc/self/status').read() if sys.platform == 'linux' else ''; "
            "peak = [l.split()[1] for l in status.splitlines() if l.startswith('VmHWM:')]; "
            "maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // (1024 if sys.platform == 'darwin' else 1); "
            "print(peak[0] if peak else maxrss)")
    done = subprocess.run([sys.executable, "-c", code, json.dumps(dict(workspace))], capture_output=True, text=True,
                          check=True, timeout=600)
    return int(done.stdout.split()[-1]) / 1024  # KiB


# -------------------------------------------------------------------------------------------------


def benchmark_problems(selected: str | None = None) -> dict[str, Problem]:
    """The problems benchmarked: registered ones built with their defaults, and QTT's accuracy objectives."""
    from optim.problems.qtt import QTTDimensionalProblem
    from optim.registry import PROBLEMS, resolve_problem_class

    problems: dict[str, Problem] = {}
    for name in PROBLEMS:
        if selected and name != selected:
            continue
        problem = resolve_problem_class(name)()
        if problem.is_analysis:
            continue  # no design variables: its accuracy objective is benchmarked on the platform below
        problems[name] = problem
    if selected in (None, "qtt"):
        problems["qtt_accuracy"] = QTTDimensionalProblem(objectives=["max_leg_force_kN", "rms_position_error_um",
                                                                     "rms_rotation_error_arcsec"])
    return problems


def run_benchmarks(selected: str | None = None, full: bool = True, echo: Callable[[str], None] = print) -> list[str]:
    lines: list[str] = []

    def emit(new: list[str]) -> None:
        for line in new:
            echo(line)
        lines.extend(new)

    emit([f"machine: {json.dumps(_machine())}", load_line("before")])
    for name, problem in benchmark_problems(selected).items():
        emit(bench_problem(name, problem))
    if selected in (None, "qtt"):
        emit(bench_kappa())
        emit(bench_robust())
        emit(bench_peer())
    if full and selected in (None, "qtt"):
        from optim.bench_processes import bench_busy_core, bench_default_run, bench_sweeps

        emit(bench_default_run())
        emit(bench_busy_core())
        emit(bench_solvers())
        emit(bench_scaling())
        emit(bench_sweeps())
    emit([load_line("after", own=full and selected in (None, "qtt"))])
    return lines


def load_line(when: str, own: bool = False) -> str:
    """The machine's load average; a warning when another process holds a core (:func:`optim.timing.busy_warning`).
    ``own``: the last minute held the bench's own two-process rows (the sweeps), which count in the average."""
    load = load_average()
    text = f"load average {when}: " + ("not known here" if load is None else f"{load:.2f} on {cores()} cores")
    if own:
        text += " (its last minute includes this bench's own two-process sweep rows)"
    warning = None if own else busy_warning(load)
    return text if warning is None else f"{text}\n{warning}"


def _machine() -> Mapping[str, object]:
    import os
    import platform

    import casadi

    return {"cpus": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__,
            "casadi": casadi.__version__, "jit": os.environ.get("OPTIM_JIT", "1") != "0"}
