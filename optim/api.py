"""The Python API: everything the command line does, from a script or a notebook.

::

    import optim

    result = optim.run("configs/qtt.yaml", overrides={"algorithm.pop_size": 40}, seed=3)
    result.pareto          # pandas DataFrame, the columns of pareto.csv
    result.history         # DataFrame, the columns of history.csv
    result.info            # what run.json holds
    result.save("results/qtt/mine")          # the run directory the CLI writes

    problem = optim.load_problem("qtt", parameters={"payload_mass_kg": 3500.0})
    objectives, constraints, feasible = problem.evaluate_design(problem.reference_design)
    front = optim.compare_fronts(["results/qtt/mine", "results/qtt/run-…"])   # DataFrame
    chosen = optim.pick_design("results/qtt/mine", knee=True, out="design.yaml")   # dict: design, objectives…
    optim.write_report("results/qtt/mine", design="design.yaml")            # results/qtt/mine/report/report.html

The command line is a thin layer over these functions (``optim run`` is :func:`run` with a run
directory). Errors are the same :class:`~optim.errors.InputError` subclasses with the same one-line
messages; nothing here prints.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from optim.assembly import Assembled, assemble, assemble_loaded
from optim.config import LoadedConfig, override_strings, validate_config
from optim.problem import Problem
from optim.solvers.base import Progress, ProgressCallback, Result

ConfigLike = str | Path | Mapping[str, Any] | LoadedConfig | Assembled


def assemble_config(config: ConfigLike, overrides: Mapping[str, Any] | Sequence[str] | None = None,
                    seed: int | None = None) -> Assembled:
    """A config given as a path, a mapping (the YAML's content), a :class:`LoadedConfig` or an
    :class:`~optim.assembly.Assembled`, with ``overrides`` (dotted key → value) and ``seed`` applied."""
    extra = override_strings(overrides) + ([f"algorithm.seed={int(seed)}"] if seed is not None else [])
    if isinstance(config, Assembled):
        config = config.loaded
    if isinstance(config, LoadedConfig):
        if not extra:
            return assemble_loaded(config)
        config, where = config.raw, config.path
        return assemble_loaded(validate_config(dict(config), where, extra))
    if isinstance(config, Mapping):
        return assemble_loaded(validate_config(dict(config), "<config>", extra))
    return assemble(config, extra)


@dataclass
class RunResult:
    """One solved config: the front, the history and the run's metadata, in memory until :meth:`save`."""

    problem: Problem
    result: Result
    info: dict[str, Any]
    config_yaml: str
    directory: Path | None = None
    _started: float = field(default=0.0, repr=False)

    @property
    def pareto(self) -> pd.DataFrame:
        """The feasible, non-dominated designs: variables, objectives, constraints ``g_<name>`` (pareto.csv)."""
        from optim.results import pareto_frame

        return pareto_frame(self.problem, self.result)

    @property
    def history(self) -> pd.DataFrame:
        """One row per generation (NSGA-II) or per subproblem (NLP): history.csv."""
        return pd.DataFrame(self.result.history)

    @property
    def tables(self) -> dict[str, pd.DataFrame]:
        """Further per-step tables (e.g. the hybrid's ``polish.csv``), by file name."""
        return {name: pd.DataFrame(rows) for name, rows in self.result.tables.items()}

    @property
    def success(self) -> bool:
        return self.result.success

    def save(self, directory: str | Path) -> Path:
        """Write the run directory the CLI writes (pareto.csv, history.csv, config.yaml, run.json).

        ``directory`` must not exist or be empty; an earlier run is never overwritten. Returns its absolute path.
        """
        from optim.results import new_run_directory, write_run

        target = new_run_directory(Path("."), "", Path(directory)).resolve()
        # run.json as the run left it (its wall time, not the time until this save)
        self.info = write_run(target, self.problem, self.result, self.config_yaml, self.info.get("seed"),
                              self._started, {k: v for k, v in self.info.items() if k != "timings_s"})
        self.directory = target
        return target


def run(config: ConfigLike, overrides: Mapping[str, Any] | Sequence[str] | None = None, *, seed: int | None = None,
        out: str | Path | None = None, progress: ProgressCallback | None = None, verbose: bool = False) -> RunResult:
    """Solve a config; with ``out``, also write its run directory as ``optim run --out`` does (checkpointed,
    resumable with ``optim run --resume``).

    ``progress`` is called with each step as an :class:`optim.solvers.base.Progress`: its ``data`` the
    step's history row (generation, evaluations, feasible, front_size, hypervolume…), its ``text`` the
    line the CLI prints.

    Ctrl-C (or SIGTERM) stops the solver at its next step, IPOPT solves included: the result is then
    partial (``result.partial``, run.json ``"status": "interrupted"``) and a run directory can be
    resumed (:mod:`optim.interrupts`).
    """
    from optim import interrupts

    assembled = assemble_config(config, overrides, seed)
    started = time.time()
    with interrupts.handling():
        if out is not None:
            from optim.runner import execute_run, resolved_config_yaml

            run_dir, result, info = execute_run(assembled, Path(out), progress, verbose, started)
            return RunResult(assembled.problem, result, info, resolved_config_yaml(assembled, assembled.problem),
                             run_dir, started)
        from optim.runner import run_in_memory

        result, info, resolved = run_in_memory(assembled, progress, verbose, started)
        return RunResult(assembled.problem, result, info, resolved, None, started)


def load_problem(name: str | type[Problem], parameters: Mapping[str, Any] | None = None, *,
                 objectives: Sequence[str] | None = None, constraints: Mapping[str, bool] | None = None,
                 bounds: Mapping[str, tuple[float, float]] | None = None,
                 reference_design: Mapping[str, float] | None = None) -> Problem:
    """A problem by registered name (``optim list``), ``module:Class``, or class, with its config sections as
    arguments (``parameters`` is ``problem.parameters``, validated the same way)."""
    from optim.registry import check_declarations, resolve_problem_class

    if isinstance(name, type):
        check_declarations(name)
        cls = name
    else:
        cls = resolve_problem_class(name, "<python>")
    return cls(parameters, bounds=bounds, objectives=objectives, constraints=constraints,
               reference_design=reference_design, source="<python>")


def to_pymoo(problem: Problem):
    """``problem`` as a :class:`pymoo.core.problem.Problem` (minimisation: a maximised objective is negated,
    constraints ``G ≤ 0``), so that ``pymoo.optimize.minimize`` runs on it with any pymoo algorithm."""
    return problem.to_pymoo()


def compare_fronts(fronts: Sequence[str | Path], *, senses: Mapping[str, str] | None = None,
                   reference: Sequence[float] | None = None, bounds: str | None = None,
                   reference_set: str | Path | None = None, allow_partial: bool = False,
                   group_by: str | None = None) -> pd.DataFrame:
    """``optim compare`` as a table: one row per front (points, hypervolume, IGD+, ε+…), all normalised alike.

    ``fronts`` are run directories, pareto CSVs or directories of runs (groups); ``senses`` names the
    objective columns of CSVs without a run.json (``{"f1": "min"}``). ``reference``, ``bounds`` and
    ``reference_set`` are compare's ``--reference``, ``--bounds`` and ``--reference-set``; the table's
    ``attrs["normalisation"]`` says which normalisation applied. The full result (coverage, groups, A12)
    is :func:`optim.compare.compare`.
    """
    import numpy as np

    from optim.compare import compare_as_given, load_fronts

    given = dict(senses or {})
    loaded = load_fronts([Path(f) for f in fronts], given, allow_partial, group_by)
    result = compare_as_given(loaded, given, None if reference is None else np.asarray(reference, dtype=float),
                              bounds, reference_set)
    table = pd.DataFrame(result.rows)
    table.attrs["normalisation"] = result.normalisation
    return table


def pick_design(run_dir: str | Path, *, knee: bool = False, weights: str | None = None, limits: str | None = None,
                row: int | None = None, out: str | Path | None = None) -> dict[str, Any]:
    """``optim pick``: one design of a run's front (the knee unless another rule is given, :mod:`optim.pick`).

    Returns what design.yaml holds (``design``, ``objectives``, ``constraints``, ``picked``…), and writes
    that file too when ``out`` is given; ``weights`` and ``limits`` are the CLI's ``NAME=W,…`` and
    ``NAME<=V,…``. A tie or an empty selection raises :class:`~optim.errors.InputError`.
    """
    from optim.pick import design_document, pick, read_run_front, write_design_file

    chosen = pick(read_run_front(Path(run_dir)), knee=knee, weights=weights, limits=limits, row=row)
    if out is not None:
        write_design_file(chosen, Path(out))
    return design_document(chosen)


def write_report(target: str | Path, *, design: str | Path | None = None, out: str | Path | None = None) -> Path:
    """``optim report``: a run's (or a sweep's) self-contained report.html; returns its path."""
    from optim.report import write_report as write

    written = write(Path(target), None if design is None else Path(design), None if out is None else Path(out))
    return next(iter(written))


__all__ = ["Progress", "RunResult", "assemble_config", "compare_fronts", "load_problem", "override_strings",
           "pick_design", "run", "to_pymoo", "write_report"]
