"""``optim bench``'s rows that time whole commands, as a user types them: the default run, its peer, sweeps.

A command's cost is more than its loop: the interpreter's start, the imports, reading and checking the config,
loading the compiled model, writing the tables — and, on a machine shared with other work, the CPU-seconds it takes
from the other processes as much as its wall time. Each row here starts fresh processes (``subprocess`` and
``os.wait4``: the wall time from the start to the reaped exit and the CPU time the operating system charged the
process) in alternating rounds (the ratios are :class:`optim.timing.PairedRatio`'s, median and range):

- :func:`bench_default_run`: ``python -m optim run qtt.yaml`` (automatic threads, and ``OPTIM_THREADS=1``)
  against NSGA-II with pymoo's defaults on the vectorised numpy peer (:mod:`optim.peer`, pop 100 × 200, seed 1),
  both fronts' hypervolumes under qtt.yaml's bounds; the time from the start to the first generation's progress
  line; the split of run.json (``timings_s``: evaluation, solver);
- :func:`bench_busy_core`: the same run with a CPU-bound process on another core, automatic threads against one;
- :func:`bench_sweeps`: the packaged 6-case sweep with 1 and 2 workers beside the machine's own 2-process scaling.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from optim.blas_threads import users_environment
from optim.timing import PairedRatio, speed_text

#: alternating rounds of the whole-process rows (issue 31: the median of at least 3 pairs)
PROCESS_ROUNDS = 3
#: NSGA-II with pymoo's defaults on the numpy peer, as a competent pymoo user runs it; prints its front as JSON
PEER_RUN = """
import json
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.optimize import minimize
from optim.peer import QTTPeerProblem
from optim.problems.qtt import QTTDimensionalProblem
found = minimize(QTTPeerProblem(QTTDimensionalProblem()), NSGA2(pop_size=100), ("n_gen", 200), seed=1)
print(json.dumps(found.F.tolist()))
"""
#: a CPU-bound process for the other core while the busy-core row runs (killed after it)
CPU_HOG = "while True:\n    pass"
#: the progress line of the first generation (``optim run`` without ``--quiet``)
FIRST_GENERATION = "gen    1/"


@dataclass(frozen=True)
class ProcessTiming:
    """One finished process: wall time [s] from its start, CPU time [s] (user + system), when the line of
    interest came [s after the start; None if it did not], and what it printed."""

    wall: float
    cpu: float
    first_line: float | None
    output: str


def timed_process(command: list[str], env: dict[str, str] | None = None, line: str | None = None) -> ProcessTiming:
    """Run ``command`` to its end; its wall and CPU time (``os.wait4``'s usage), and when a line starting with
    ``line`` reached its standard output or error."""
    start = time.perf_counter()
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    first, lines = None, []
    assert child.stdout is not None
    for text in child.stdout:
        lines.append(text)
        if first is None and line is not None and text.startswith(line):
            first = time.perf_counter() - start
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        raise RuntimeError(f"{' '.join(command[:4])} … exited with {child.returncode}: {''.join(lines)[-500:]}")
    return ProcessTiming(wall, usage.ru_utime + usage.ru_stime, first, "".join(lines))


def _default_run(work: Path, label: str, threads: str | None) -> tuple[ProcessTiming, Path]:
    from optim.examples import example_path

    out = work / label
    env = {**os.environ, **({"OPTIM_THREADS": threads} if threads else {})}
    command = [sys.executable, "-m", "optim", "run", str(example_path("qtt.yaml")), "--out", str(out)]
    return timed_process(command, env, FIRST_GENERATION), out


def _front_hypervolumes(fronts: dict[str, object]) -> dict[str, float]:
    """Each front's hypervolume (both objectives minimised) under qtt.yaml's bounds."""
    import numpy as np

    from optim.assembly import build_problem
    from optim.config import load_config
    from optim.examples import example_path
    from optim.indicators import bounded_hypervolume

    ideal, nadir = build_problem(load_config(example_path("qtt.yaml"))).hypervolume_bounds
    return {name: bounded_hypervolume(np.asarray(F, dtype=float), ideal, nadir) for name, F in fronts.items()}


def bench_default_run(rounds: int = PROCESS_ROUNDS) -> list[str]:
    """The default run as whole processes against the peer's: wall and CPU time, first generation, run.json's split.

    Each round runs the default run with automatic threads, with ``OPTIM_THREADS=1``, and the peer, in turn.
    """
    import pandas as pd

    times: dict[str, list[float]] = {key: [] for key in (
        "wall", "cpu", "wall 1", "cpu 1", "peer wall", "peer cpu", "first", "evaluation", "solver")}
    fronts: dict[str, object] = {}
    with tempfile.TemporaryDirectory() as work:
        for k in range(rounds):
            run, out = _default_run(Path(work), f"auto-{k}", None)
            single, _ = _default_run(Path(work), f"one-{k}", "1")
            peer = timed_process([sys.executable, "-c", PEER_RUN], env=users_environment())
            split = json.loads((out / "run.json").read_text(encoding="utf-8"))["timings_s"]
            for key, value in (("wall", run.wall), ("cpu", run.cpu), ("wall 1", single.wall), ("cpu 1", single.cpu),
                               ("peer wall", peer.wall), ("peer cpu", peer.cpu), ("first", run.first_line),
                               ("evaluation", split["evaluation"]), ("solver", split["solver"])):
                times[key].append(float("nan") if value is None else value)
        # every round runs the same seed: the last round's fronts stand for all
        fronts["project"] = pd.read_csv(out / "pareto.csv")[["max_leg_force_kN", "max_condition_number"]]
        fronts["peer"] = json.loads(peer.output.strip().splitlines()[-1])
    volumes = _front_hypervolumes(fronts)
    wall, cpu = PairedRatio.of(times, "wall", "peer wall"), PairedRatio.of(times, "cpu", "peer cpu")
    median = {key: statistics.median(values) for key, values in times.items()}
    first = sorted(times["first"])
    share = sorted(s / e for s, e in zip(times["solver"], times["evaluation"], strict=True))
    threads_wall, threads_cpu = PairedRatio.of(times, "wall", "wall 1"), PairedRatio.of(times, "cpu", "cpu 1")
    return [
        f"run qtt        whole process vs numpy peer, wall     {wall.text(8)}; {median['wall']:.2f} s against "
        f"{median['peer wall']:.2f} s (issue 31's target: 2.5× faster)",
        f"run qtt        whole process vs numpy peer, CPU      {cpu.text(8)}; {median['cpu']:.2f} against "
        f"{median['peer cpu']:.2f} CPU-s (target: at most 0.5× the peer's, 2.0× less)",
        f"run qtt        hypervolume of the fronts              {volumes['project']:.6f} against {volumes['peer']:.6f}",
        f"run qtt        start to the first generation          {statistics.median(first):8.2f} s "
        f"({first[0]:.2f}–{first[-1]:.2f} in {rounds} runs; target at most 1 s)",
        f"run qtt        run.json solver / evaluation           {statistics.median(share):8.2f} "
        f"({share[0]:.2f}–{share[-1]:.2f}; evaluation {median['evaluation']:.2f} s, solver {median['solver']:.2f} s; "
        "target at most 0.5)",
        f"run qtt        automatic threads vs OPTIM_THREADS=1   {threads_wall.text(8)} wall, "
        f"{threads_cpu.text(0)} in CPU-s (quiet machine)",
    ]


def bench_busy_core(rounds: int = PROCESS_ROUNDS) -> list[str]:
    """The default run with a CPU-bound process on another core: automatic threads against ``OPTIM_THREADS=1``."""
    times: dict[str, list[float]] = {"auto": [], "one": []}
    hog = subprocess.Popen([sys.executable, "-c", CPU_HOG])
    try:
        with tempfile.TemporaryDirectory() as work:
            for k in range(rounds):
                times["auto"].append(_default_run(Path(work), f"busy-auto-{k}", None)[0].wall)
                times["one"].append(_default_run(Path(work), f"busy-one-{k}", "1")[0].wall)
    finally:
        hog.kill()
        hog.wait()
    ratio = PairedRatio.of(times, "auto", "one")
    return [f"run qtt        busy core: automatic vs 1 thread       {ratio.text(8)} wall; {ratio.measured:.2f} s "
            f"against {ratio.baseline:.2f} s (target: not slower)"]


#: rounds of alternating pairs (one worker, then two) of every sweep variant; the median pair's ratio is reported
SWEEP_REPEATS = 3
#: fixed pure-Python work (about 1.5 s here) run as one process and as two at once: the machine's own scaling
#: from one core to two, which no two-worker sweep can exceed (on this machine the host shares the second core)
CPU_BURN = "s = 0\nfor i in range(15_000_000):\n    s += i"


def bench_sweeps(repeats: int = SWEEP_REPEATS) -> list[str]:
    """The packaged sweep ``sweeps/qtt_seeds.yaml`` (6 cases of 0.6-1.7 s on two cores) as a user types it, ``python -m
    optim sweep … --workers 1`` against ``--workers 2``, each a fresh process (its imports, the workers' start and
    exit included): the local process pool by default (one worker evaluates on every core, two share them); with
    one model thread per worker (``OPTIM_THREADS=1``: the processes' own scaling, as when one worker was one
    core); on a Dask LocalCluster. Beside them the machine's own scaling (:data:`CPU_BURN`: two copies at once
    against one, as throughput). Each round runs every pair once, one worker then two, so that the load of the
    machine falls on all alike; the median of ``repeats`` ratios is reported with its range."""
    from optim.examples import example_path

    sweep = str(example_path("sweeps/qtt_seeds.yaml"))
    try:
        import distributed  # noqa: F401 - only whether the Dask row can run
        variants: tuple[tuple[str, str | None], ...] = (("local", None), ("local", "1"), ("dask", None))
    except ImportError:
        variants = (("local", None), ("local", "1"))
    labels = {("local", None): "local", ("local", "1"): "local, 1 thread", ("dask", None): "dask"}

    def burn(copies: int) -> None:
        children = [subprocess.Popen([sys.executable, "-c", CPU_BURN]) for _ in range(copies)]
        for child in children:
            child.wait()

    def timed(step: Callable[..., object], *args: Any, **kwargs: Any) -> float:
        start = time.perf_counter()
        step(*args, **kwargs)
        return time.perf_counter() - start

    pairs: dict[Any, list[tuple[float, float]]] = {variant: [] for variant in ("machine", *variants)}
    with tempfile.TemporaryDirectory() as work:
        for repeat in range(repeats):
            one, two = timed(burn, 1), timed(burn, 2)
            pairs["machine"].append((2 * one, two))  # two copies' work: throughput of two cores against one
            for executor, threads in variants:
                environment = {**os.environ, **({"OPTIM_THREADS": threads} if threads else {})}
                pair = []
                for workers in (1, 2):
                    command = [sys.executable, "-m", "optim", "sweep", sweep, "--quiet", "--executor", executor,
                               "--out", str(Path(work) / f"{executor}{threads}-{workers}-{repeat}"),
                               "--workers", str(workers)]
                    pair.append(timed(subprocess.run, command, env=environment, check=True,
                                      stdout=subprocess.DEVNULL, timeout=600))
                pairs[(executor, threads)].append((pair[0], pair[1]))
    lines = []
    for variant, timings in pairs.items():
        ratios = sorted(one / two for one, two in timings)  # > 1: two took less time than one
        summary = (f"{speed_text(1.0, statistics.median(ratios), 6)} (time of one over two "
                   f"{ratios[0]:.2f}-{ratios[-1]:.2f}")
        if variant == "machine":
            lines.append(f"machine         2 CPU-bound processes vs 1 {summary}; the ceiling of the rows below)")
        else:
            one, two = statistics.median(t[0] for t in timings), statistics.median(t[1] for t in timings)
            lines.append(f"sweep qtt_seeds {labels[variant]:<15} 2 workers vs 1 {summary}; "
                         f"median {one:.1f} s → {two:.1f} s)")
    if len(variants) < 3:
        lines.append("sweep qtt_seeds dask            not measured: dask.distributed is not installed "
                     "(pip install -e '.[dask]')")
    return lines
