"""The run directory (docs/design.md §5): ``pareto.csv``, ``history.csv``, ``config.yaml``, ``run.json``.

Every file is written to a temporary name in the same directory and renamed into place, so a
killed run never leaves a half-written file; ``run.json`` is written last, so a directory without
it (or with ``status: interrupted``) is recognisably incomplete. The directory is read back, bounded and
validated, by :mod:`optim.run_directory` (whose readers are re-exported here).
"""

from __future__ import annotations

import hashlib
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from optim.atomic import atomic_write_json, atomic_write_text, default_file_mode  # noqa: F401 - re-exported
from optim.csv_writer import csv_text, rows_csv_text
from optim.errors import InputError
from optim.problem import Problem
from optim.run_directory import (  # noqa: F401 - the names and readers of a run directory, re-exported
    CONFIG_HEADER,
    CONFIG_YAML,
    HISTORY_CSV,
    PARETO_CSV,
    RUN_JSON,
    UNREADABLE,
    check_config_unedited,
    is_completed,
    latest_run,
    read_run_info,
)
from optim.solvers.base import Result

if TYPE_CHECKING:  # pandas is imported where a table is built or read, not on a run's way in
    import pandas as pd


def new_run_directory(root: Path, name: str, explicit: Path | None = None) -> Path:
    """Create a fresh run directory; never reuse a non-empty one.

    With ``explicit`` (``--out DIR``) that directory is used if it does not exist or is empty;
    otherwise ``root/name/run-YYYYmmdd-HHMMSS`` with ``-2``, ``-3``… appended if taken.
    """
    if explicit is not None:
        explicit = Path(explicit)
        if explicit.exists() and (not explicit.is_dir() or any(explicit.iterdir())):
            raise InputError(
                f"--out {explicit}: already exists and is not empty; choose a new directory "
                "(an earlier run is never overwritten)"
            )
        explicit.mkdir(parents=True, exist_ok=True)
        return explicit
    return new_directory(Path(root) / name, "run")


def new_directory(parent: Path, prefix: str) -> Path:
    """Create and return ``parent/<prefix>-YYYYmmdd-HHMMSS`` (``-2``, ``-3``… appended if taken), never an old one."""
    parent.mkdir(parents=True, exist_ok=True)
    stamp = datetime.now().strftime(f"{prefix}-%Y%m%d-%H%M%S")
    candidate, k = parent / stamp, 1
    while True:
        try:
            candidate.mkdir()
            return candidate
        except FileExistsError:
            k += 1
            candidate = parent / f"{stamp}-{k}"


def config_file_text(resolved: str) -> str:
    """config.yaml's content: the resolved config under a header recording its SHA-256 (:data:`CONFIG_HEADER`)."""
    return CONFIG_HEADER.format(digest=hashlib.sha256(resolved.encode()).hexdigest()) + resolved


def constraint_column(name: str) -> str:
    """CSV column of a constraint: ``g_<name>`` (dimensionless, ≤ 0 feasible)."""
    return f"g_{name}"


def pareto_columns(problem: Problem, result: Result) -> dict[str, Any]:
    """The Pareto set's columns, in pareto.csv's order: variables, objectives, constraints (units in the names).

    A catalogue variable's column holds the row's position in the catalogue (what ``pick`` and ``evaluate`` read
    back); beside it, ``<variable>_designation`` names the row (``CHS 114.3x6.3``) and ``<variable>_<column>``
    gives each of its numbers (``leg_1_tube_outside_diameter_mm``), as the catalogue holds them. Raises
    FloatingPointError where a number is not finite (pareto.csv never holds NaN or inf).
    """
    columns: dict[str, Any] = {}
    text_columns: list[str] = []
    for j, variable in enumerate(problem.variables):
        columns[variable.name] = result.X[:, j]
        catalogue = variable.catalogue
        if catalogue is not None:
            rows = np.rint(result.X[:, j]).astype(int)
            text_columns.append(f"{variable.name}_designation")
            columns[text_columns[-1]] = [catalogue.designations[r] for r in rows]
            for column in catalogue.column_names:
                columns[f"{variable.name}_{column}"] = catalogue.columns[column][rows]
    for k, name in enumerate(problem.objective_names):
        columns[name] = result.F[:, k]
    for k, name in enumerate(problem.constraint_names):
        columns[constraint_column(name)] = result.G[:, k]
    columns.update(result.columns)  # a robust run's nominal objectives and verification
    for name, values in columns.items():
        if name not in text_columns and not np.all(np.isfinite(np.asarray(values, dtype=float))):
            raise FloatingPointError("refusing to write a non-finite value to pareto.csv")
    return columns


def pareto_frame(problem: Problem, result: Result) -> pd.DataFrame:
    """The Pareto set as a table (:func:`pareto_columns`), pareto.csv's content."""
    import pandas as pd

    return pd.DataFrame(pareto_columns(problem, result))


def git_commit() -> str | None:
    """The commit of the working tree the code runs from, if it is a git checkout."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=Path(__file__).resolve().parent, capture_output=True,
            text=True, timeout=5, check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def versions() -> dict[str, str]:
    """run.json's ``versions``: what a checkpoint records (:func:`optim.checkpoint.library_versions`) and pandas."""
    from importlib.metadata import version

    from optim.checkpoint import library_versions

    return {**library_versions(), "pandas": version("pandas")}  # pandas itself is not imported by a run


def write_run(
    run_dir: Path,
    problem: Problem,
    result: Result,
    resolved_config_yaml: str,
    seed: int | None,
    started: float,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Write the four files of a run directory; return the run.json content."""
    io_start = time.perf_counter()
    from optim.checkpoint import inject_fault

    atomic_write_text(run_dir / CONFIG_YAML, config_file_text(resolved_config_yaml))
    atomic_write_text(run_dir / PARETO_CSV, csv_text(pareto_columns(problem, result)))
    inject_fault("between_result_files")
    atomic_write_text(run_dir / HISTORY_CSV, rows_csv_text(result.history))
    for name, rows in result.tables.items():
        atomic_write_text(run_dir / name, rows_csv_text(rows))
    io_seconds = time.perf_counter() - io_start
    info = run_info(problem, result, seed, started, io_seconds)
    if extra:
        info.update(extra)
    atomic_write_json(run_dir / RUN_JSON, info)
    return info


def run_info(problem: Problem, result: Result, seed: int | None, started: float, io_seconds: float) -> dict[str, Any]:
    """What run.json holds for a solver's result (status, timings, objectives, versions, modelling choices…)."""
    return {
        "status": "interrupted" if result.partial else ("completed" if result.success else "failed"),
        "solver_status": result.status,
        "message": result.message,
        "success": result.success,
        "partial": result.partial,
        "problem": problem.name,
        "seed": seed,
        "evaluations": result.n_eval,
        "generations": result.n_gen,
        "front_size": int(len(result.X)),
        "wall_time_s": time.time() - started,
        "timings_s": {**result.timings_s, "io": io_seconds},
        "objectives": [{"name": o.name, "sense": o.sense, "unit": o.unit, "description": o.description}
                       for o in problem.objectives],
        "constraints": [constraint_column(c.name) for c in problem.constraints],
        "modelling_choices": problem.modelling_choices(),
        **{k: v for k, v in result.extra.items()},
        "versions": versions(),
        "git_commit": git_commit(),
        "command": sys.argv,
        "finished_at": datetime.now(UTC).isoformat(timespec="seconds"),
    }
