"""The figures of run directories as PNG (or SVG, PDF) files: ``optim plot`` and ``optim report`` write these.

- ``pareto.png`` — the fronts overlaid, axes labelled with unit and sense;
- ``parallel_<run>.png`` — each run's front in its design variables, each within its bounds;
- ``convergence.png`` and ``convergence.csv`` — each run's hypervolume against its budget, on one
  normalisation when the runs share their ``problem.hypervolume_bounds``.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from optim.compare import Front, recorded_bounds
from optim.results import HISTORY_CSV, PARETO_CSV, read_run_info


def optional_table(path: Path) -> pd.DataFrame:
    """A CSV a run may lack (history.csv): its table, or an empty one when it is missing or empty."""
    try:
        return pd.read_csv(path) if path.is_file() else pd.DataFrame()
    except pd.errors.EmptyDataError:
        return pd.DataFrame()


def objective_labels(fronts: Sequence[Front], runs: Sequence[Path]) -> list[str]:
    """Axis labels of the first front's objectives: name, sense, and the unit and description of a run.json."""
    from optim.plotting import axis_label

    described = {o["name"]: o for run in runs for o in (read_run_info(run) or {}).get("objectives", [])
                 if isinstance(o, dict) and "name" in o}
    first = fronts[0]
    return [axis_label(n, s, described.get(n, {}).get("description"), described.get(n, {}).get("unit"))
            for n, s in zip(first.objectives, first.senses, strict=True)]


def run_directories(paths: Sequence[Path]) -> list[Path]:
    """The run directories among ``paths`` (a front CSV's directory counts if it holds a run's pareto.csv)."""
    candidates = dict.fromkeys(p if p.is_dir() else p.parent for p in paths)
    return [r for r in candidates if (r / PARETO_CSV).is_file() and read_run_info(r) is not None]


def write_front_figures(fronts: Sequence[Front], paths: Sequence[Path], out: Path, x: str = "evaluations",
                        formats: Sequence[str] = ("png",)) -> list[Path]:
    """pareto, parallel coordinates and convergence figures of ``fronts`` (read from ``paths``) into ``out``."""
    from optim.plotting import pareto_figure, save_figure

    out.mkdir(parents=True, exist_ok=True)
    runs = run_directories(paths)
    labels = objective_labels(fronts, runs)
    first = fronts[0]
    written = save_figure(pareto_figure([(f.label, f.F) for f in fronts], first.objectives, first.senses, labels),
                          out / "pareto.png", formats=formats)
    for run in runs:
        written += parallel_coordinates(run, out, first.objectives[0], labels[0], formats)
    histories = []
    for run in runs:
        history = optional_table(run / HISTORY_CSV)
        if {"generation", "evaluations", "hypervolume"} <= set(history.columns):
            histories.append((run.name, history, recorded_bounds(run)))
    if histories:
        written += convergence(histories, out, x, formats)
    return written


def variable_bounds(run: Path) -> dict[str, list[float]]:
    """The design variables' bounds recorded in a run's config.yaml (name → [lower, upper])."""
    from optim.config import read_yaml_file

    config = read_yaml_file(run / "config.yaml") if (run / "config.yaml").is_file() else {}
    return ((config or {}).get("problem") or {}).get("variables") or {}


def parallel_coordinates(run: Path, out: Path, colour_by: str, colour_label: str, formats) -> list[Path]:
    """parallel_<run>: the run's front in its design variables, each within its bounds (from config.yaml)."""
    from optim.plotting import parallel_coordinates_figure, save_figure

    bounds = variable_bounds(run)
    table = pd.read_csv(run / PARETO_CSV)
    names = [n for n in bounds if n in table.columns]
    if not names or not len(table) or colour_by not in table.columns:
        return []
    lower = np.array([bounds[n][0] for n in names], float)
    upper = np.array([bounds[n][1] for n in names], float)
    figure = parallel_coordinates_figure(table[names].to_numpy(float), names, lower, upper,
                                         table[colour_by].to_numpy(float), colour_label)
    return save_figure(figure, out / f"parallel_{run.name}.png", formats=formats)


def convergence_normalisation(histories) -> str:
    """What the convergence curves' hypervolumes are normalised by (a note on stderr if they differ)."""
    bounds = [b for _, _, b in histories]
    if all(b is not None and b == bounds[0] for b in bounds):
        return "problem.hypervolume_bounds, the same for every run"
    if len(histories) == 1:
        return "the run's own: its generations' union"
    print("note: plot: the runs record different (or no) problem.hypervolume_bounds, so each convergence curve "
          "is normalised by its own run and their heights cannot be compared; give the config "
          "problem.hypervolume_bounds", file=sys.stderr)
    return "each run's own union: heights not comparable"


def convergence(histories, out: Path, x: str, formats) -> list[Path]:
    """convergence.png and convergence.csv: each run's hypervolume against its budget, on one normalisation if the
    runs share their problem.hypervolume_bounds (else each is its own, and the figure says so)."""
    from optim.atomic import atomic_write_text
    from optim.plotting import convergence_figure, save_figure

    normalisation = convergence_normalisation(histories)
    column = "evaluations" if x == "evaluations" else "generation"
    figure = convergence_figure([(name, h[column].to_numpy(), h["hypervolume"].to_numpy()) for name, h, _ in histories],
                                xlabel=x, normalisation=normalisation)
    written = save_figure(figure, out / "convergence.png", formats=formats)
    table = pd.concat([pd.DataFrame({"run": name, "generation": h["generation"], "evaluations": h["evaluations"],
                                     "hypervolume": h["hypervolume"], "normalisation": normalisation})
                       for name, h, _ in histories])
    atomic_write_text(out / "convergence.csv", table.to_csv(index=False))
    return [*written, out / "convergence.csv"]
