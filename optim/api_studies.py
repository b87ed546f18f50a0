"""The Python API of what follows runs: compare fronts, pick a design, write a report, run a sweep.

Part of :mod:`optim.api` (import these from there, or from ``optim``); the CLI's ``compare``, ``pick``,
``report`` and ``sweep`` call them.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from optim.api_values import (
    alpha_from,
    bounds_from,
    callback,
    flag,
    limits_from,
    optional_path,
    path_from,
    reference_from,
    reference_set_from,
    senses_from,
    sweep_arguments,
    weights_from,
    whole_number,
)
from optim.errors import InputError, InputTypeError, shown

if TYPE_CHECKING:
    import pandas as pd

    from optim.compare import Comparison, Front
    from optim.pick import Limit, RunFront


def compare_fronts(fronts: Sequence[str | Path | Front], *, senses: Mapping[str, str] | None = None,
                   reference: Sequence[float] | Mapping[str, float] | None = None,
                   bounds: str | Path | tuple[Any, Any] | None = None,
                   reference_set: str | Path | Sequence[Sequence[float]] | None = None, alpha: float = 0.05,
                   allow_partial: bool = False, group_by: str | None = None,
                   full: bool = False) -> pd.DataFrame | Comparison:
    """Quality indicators of Pareto fronts side by side, all normalised alike (``optim compare``).

    Parameters
    ----------
    fronts : sequence of str, Path or optim.compare.Front
        Run directories, pareto CSV files, directories of run directories (a group each, e.g. a
        sweep's seeds), or fronts already loaded by :func:`optim.compare.load_fronts`.
    senses : mapping of str to {"min", "max"}, optional
        The objective columns of CSVs without a run.json, ``{"f1": "min", "f2": "max"}``.
    reference : sequence of float or mapping, optional
        A fixed hypervolume reference point in the objectives' units (in the fronts' objective
        order, or by name); the hypervolume is then the raw values' (with ``bounds``: normalised).
        Default: 10 % beyond the nadir of the normalisation.
    bounds : (ideal, nadir), "union", or str or Path, optional
        The normalisation: ideal and nadir each a mapping by objective (or a sequence in the fronts'
        order) in the objectives' units; ``"union"`` for the union's even where the runs record
        bounds; a run directory (its ``problem.hypervolume_bounds``) or a front file (its best and
        worst values). Default: the runs' own bounds when they all record the same, else the union's.
    reference_set : str, Path or array-like, optional
        A known front IGD+ and ε+ measure to: a CSV file, or points (one row each, objectives in the
        fronts' order, natural units). Default: the union's non-dominated points.
    alpha : float
        Significance level of the rank-sum test between groups, in (0, 1).
    allow_partial : bool
        Also compare interrupted runs and runs without run.json.
    group_by : str, optional
        Split a sweep directory into groups by one override of its case names, e.g. ``"pop_size"``.
    full : bool
        Return the whole :class:`optim.compare.Comparison` (the table's rows, coverage, groups and
        their tests, as ``optim compare --json`` prints) instead of the table.

    Returns
    -------
    pandas.DataFrame or optim.compare.Comparison
        One row per front: ``label``, ``group``, ``source``, ``points``, ``hypervolume``,
        ``igd_plus``, ``epsilon_additive``; ``attrs["normalisation"]`` says which normalisation
        applied. With ``full``, the Comparison.

    Raises
    ------
    InputError
        A path that is no front, fronts of different objectives, bad senses, bounds or reference,
        or fronts too large to compare (:data:`optim.compare.MAX_FRONT_BYTES`,
        :data:`optim.compare.MAX_COMPARISONS`).
    InputTypeError
        ``fronts`` a single path or a ``set`` (the table's order follows it), an item that is no
        path or Front, ``allow_partial`` or ``full`` not a bool.

    Examples
    --------
    >>> import tempfile, optim
    >>> small = {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}}
    >>> tmp = tempfile.TemporaryDirectory()
    >>> runs = [optim.run("configs/qtt.yaml", small, seed=s, out=f"{tmp.name}/seed-{s}").directory for s in (1, 6)]
    >>> table = optim.compare_fronts(runs)
    >>> table[["label", "points", "hypervolume"]].values.tolist()
    [['seed-1', 2, 0.0], ['seed-6', 2, 0.0]]
    >>> print(table.attrs["normalisation"])
    fixed by the runs' problem.hypervolume_bounds (run.json): ideal → 0, nadir → 1, as their history.csv

    Both fronts lie beyond the config's nadir, so their hypervolumes are 0 there. Normalised by
    other bounds, in the objectives' units (kN and 1), they differ:

    >>> ideal, nadir = {"max_leg_force_kN": 20, "max_condition_number": 2}, {"max_leg_force_kN": 40,
    ...                                                                        "max_condition_number": 16}
    >>> optim.compare_fronts(runs, bounds=(ideal, nadir))["hypervolume"].round(3).tolist()
    [0.404, 0.692]
    >>> union = optim.compare_fronts(runs, bounds="union", full=True)
    >>> union.coverage
    {'seed-1': {'seed-6': 0.0}, 'seed-6': {'seed-1': 0.5}}
    >>> tmp.cleanup()
    """
    import pandas as pd

    from optim.compare import Front, compare, load_fronts, parse_bounds

    given = senses_from(senses)
    if isinstance(fronts, str | bytes | os.PathLike | set | frozenset) or not isinstance(fronts, Iterable):
        raise InputTypeError(f"fronts: got {shown(fronts)}, expected a list of run directories, front files or "
                             "directories of runs (a list even for one; a set has no order)")
    items = list(fronts)
    allow_partial, full = flag(allow_partial, "allow_partial"), flag(full, "full")
    if group_by is not None and not isinstance(group_by, str):
        raise InputTypeError(f"group_by: got {shown(group_by)}, expected the name of an override (a str) or None")
    if not items:
        raise InputError("fronts: got none, expected at least one run directory, front file or directory of runs")
    if all(isinstance(item, Front) for item in items):
        loaded = items
    elif any(isinstance(item, Front) for item in items):
        raise InputError("fronts: expected paths or loaded fronts, not both")
    else:
        loaded = load_fronts([path_from(item, "fronts") for item in items], given, allow_partial, group_by)
    names = loaded[0].objectives
    if isinstance(bounds, str | Path):  # "union", a run directory or a front file (or the CLI's IDEAL:NADIR)
        bounds = parse_bounds(str(bounds), loaded, given)
    elif bounds is not None:
        bounds = bounds_from(bounds, names)
    result = compare(loaded, reference_from(reference, names), bounds, reference_set_from(reference_set, loaded, given),
                     alpha_from(alpha))
    if full:
        return result
    table = pd.DataFrame(result.rows)
    table.attrs["normalisation"] = result.normalisation
    return table


def pick_design(run: str | Path | RunFront, *, knee: bool = False, weights: Mapping[str, float] | None = None,
                limits: Mapping[str, Any] | Sequence[str | Limit] | None = None, row: int | None = None,
                out: str | Path | None = None) -> dict[str, Any]:
    """One design of a run's front, chosen by a stated rule (``optim pick``; the rules: :mod:`optim.pick`).

    Only feasible rows are considered, in the objectives' own senses. With no rule, the knee.

    Parameters
    ----------
    run : str, Path or optim.pick.RunFront
        A completed run directory (or its front as :func:`optim.pick.read_run_front` reads it).
    knee : bool
        The compromise design: nearest to the ideal point of the front normalised per objective.
    weights : mapping of str to float, optional
        Deb's pseudo-weights by objective, ``{"max_leg_force_kN": 0.7, "max_condition_number": 0.3}``
        (each ≥ 0, unnamed objectives 0, normalised to sum 1): the design whose pseudo-weights are
        nearest. The CLI's text ``"NAME=W,…"`` is taken too.
    limits : mapping or sequence, optional
        Only designs meeting every limit, on any column of pareto.csv, by column:
        ``{"max_condition_number": ("<=", 1.9)}``; a list of such pairs bounds one column from both
        sides (``{"r_B1_mm": [(">=", 2500), ("<=", 2800)]}``). Or as text, a sequence of
        ``"NAME<=V"`` / ``"NAME>=V"`` (one string may join several by commas). Among the designs
        left, the best of the one objective without a limit, else the knee (or ``weights``).
    row : int, optional
        Row ``row`` of pareto.csv (0 = first), alone.
    out : str or Path, optional
        Also write the choice as a design file (design.yaml), which :func:`evaluate_design`,
        :func:`write_report` and ``optim analyze --design`` read.

    Returns
    -------
    dict
        What the design file holds: ``design`` (variables by name), ``units``, ``objectives``,
        ``senses``, ``constraints``, ``feasible`` and ``picked`` (``run``, ``row``, ``rule``,
        ``front_size``…).

    Raises
    ------
    InputError
        No such run or an unfinished one, a weight or limit naming no objective or column, a tie
        (two rows equally near), or a selection no feasible design meets.
    InputTypeError
        ``row`` not an int (``1.5``, ``True``), ``knee`` not a bool, ``run`` or ``out`` no path.

    Examples
    --------
    >>> import tempfile, optim
    >>> small = {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}}
    >>> tmp = tempfile.TemporaryDirectory()
    >>> run = optim.run("configs/qtt.yaml", small, seed=1, out=f"{tmp.name}/run").directory
    >>> chosen = optim.pick_design(run, limits={"max_condition_number": ("<=", 10.0)}, out=f"{tmp.name}/design.yaml")
    >>> print(chosen["picked"]["rule"])
    limits max_condition_number <= 10 (1 of 2 feasible rows meet them); best max_leg_force_kN (min) among them
    >>> chosen["picked"]["row"], {name: round(value, 2) for name, value in chosen["objectives"].items()}
    (1, {'max_leg_force_kN': 32.94, 'max_condition_number': 5.56})
    >>> weighted = optim.pick_design(run, weights={"max_leg_force_kN": 0.9, "max_condition_number": 0.1})
    >>> weighted["picked"]["row"], round(weighted["design"]["r_B1_mm"], 1)
    (0, 2294.6)

    The two designs of this small front are equally near the ideal point, so the knee is the
    engineer's choice, not a coin's:

    >>> optim.pick_design(run, knee=True)
    Traceback (most recent call last):
    ...
    optim.errors.InputError: --knee: rows 0, 1 tie (1); choose one with --row N, or add a --limit
    >>> tmp.cleanup()
    """
    from optim.pick import RunFront, design_document, pick, read_run_front, write_design_file

    knee, row = flag(knee, "knee"), None if row is None else whole_number(row, "row")
    out = optional_path(out, "out")
    front = run if isinstance(run, RunFront) else read_run_front(path_from(run, "run"))
    chosen = pick(front, knee=knee, weights=weights_from(weights, front.objectives),
                  limits=limits_from(limits, list(front.table.columns)), row=row)
    if out is not None:
        write_design_file(chosen, out)
    return design_document(chosen)


def write_report(target: str | Path, *, design: str | Path | None = None, out: str | Path | None = None,
                 all_files: bool = False) -> Path | dict[Path, str]:
    """One self-contained, interactive report.html of a run or a sweep (``optim report``).

    Parameters
    ----------
    target : str or Path
        A completed run directory, or a sweep directory (holding summary.csv).
    design : str or Path, optional
        A design file of :func:`pick_design`: highlighted on the front and analysed (default: the
        knee). Not for a sweep.
    out : str or Path, optional
        Where report.html and its PNG figures go (default ``TARGET/report``; its files are replaced).
    all_files : bool
        Return every file written with what it is, report.html first, as ``optim report`` lists them.

    Returns
    -------
    Path or dict of Path to str
        report.html (it opens offline: the plotting library is embedded), or with ``all_files``
        every file written → its description.

    Raises
    ------
    InputError
        No such run or sweep, an unfinished run, or a design file of another problem.

    Examples
    --------
    >>> import tempfile, optim
    >>> small = {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}}
    >>> tmp = tempfile.TemporaryDirectory()
    >>> run = optim.run("configs/qtt.yaml", small, seed=1, out=f"{tmp.name}/run").directory
    >>> page = optim.write_report(run)
    >>> page.relative_to(run).as_posix(), page.stat().st_size > 1e6
    ('report/report.html', True)
    >>> for path, description in optim.write_report(run, out=f"{tmp.name}/again", all_files=True).items():
    ...     print(path.name, "-", description)
    report.html - the report (... MB; opens offline in a browser)
    pareto.png - figure (PNG) of the report
    parallel_run.png - figure (PNG) of the report
    convergence.png - figure (PNG) of the report
    >>> tmp.cleanup()
    """
    from optim.report import write_report as write

    target, design, out = path_from(target, "target"), optional_path(design, "design"), optional_path(out, "out")
    all_files = flag(all_files, "all_files")
    written = write(target, design, out)
    return written if all_files else next(iter(written))


def run_sweep(sweep_file: str | Path, out: str | Path | None = None, workers: int | None = None,
              executor: str = "local", scheduler: str | None = None,
              progress: Callable[[str], None] | None = None) -> pd.DataFrame:
    """Every case of a sweep file, each into its own run directory, and their summary (``optim sweep``).

    Every case is validated before any runs; a failing case is recorded and the others go on.
    Running it again skips finished cases and resumes unfinished ones from their checkpoints.
    Ctrl-C (or SIGTERM) stops the workers and writes summary.csv with the unfinished cases marked.
    (Named ``run_sweep``: ``optim.sweep`` is the module that runs it.)

    Parameters
    ----------
    sweep_file : str or Path
        A sweep file (base config, ``set``, ``grid`` or ``cases`` of overrides, ``seeds``;
        :mod:`optim.sweep`), e.g. ``configs/sweeps/qtt_seeds.yaml``.
    out : str or Path, optional
        The sweep directory (default ``results/sweeps/<name>``).
    workers : int, optional
        Processes of the local pool, or Dask workers of a LocalCluster (default: one per core this
        process may use).
    executor : {"local", "dask"}
        A local process pool, or Dask distributed.
    scheduler : str, optional
        With ``executor="dask"``: an existing scheduler's address, e.g. ``"tcp://10.0.0.5:8786"``
        (default: start a LocalCluster).
    progress : callable, optional
        Called with each progress line (the CLI prints them on stderr).

    Returns
    -------
    pandas.DataFrame
        summary.csv: one row per case (``case``, ``status``, ``front_size``, ``hypervolume``,
        ``wall_time_s`` in s…); ``attrs["directory"]`` is the sweep directory.

    Raises
    ------
    InputError
        A bad sweep file or case (before any case runs), or a case directory holding something else.
    optim.sweep.SweepInterrupted
        Ctrl-C or SIGTERM stopped the sweep; its ``summary`` is the table written.

    Examples
    --------
    >>> import tempfile, optim
    >>> from pathlib import Path
    >>> from optim.examples import example_path
    >>> tmp = Path(tempfile.mkdtemp())
    >>> _ = (tmp / "seeds.yaml").write_text(f"base: {example_path('configs/qtt.yaml')}\\n"
    ...                                     "set: {algorithm.pop_size: 8, algorithm.termination.n_gen: 2}\\n"
    ...                                     "seeds: [1, 6]\\n")
    >>> summary = optim.run_sweep(tmp / "seeds.yaml", out=tmp / "sweep", workers=1)
    >>> summary[["case", "status", "front_size"]].values.tolist()
    [['seed=1', 'ok', 2], ['seed=6', 'ok', 2]]
    >>> sorted(path.name for path in (tmp / "sweep").iterdir())
    ['seed=1', 'seed=6', 'summary.csv']
    >>> import shutil; shutil.rmtree(tmp)
    """
    from optim import interrupts
    from optim.sweep import run_sweep as run_cases

    workers, executor = sweep_arguments(workers, executor, scheduler)
    sweep_file, out, progress = path_from(sweep_file, "sweep_file"), optional_path(out, "out"), callback(progress,
                                                                                                       "progress")
    with interrupts.handling():
        return run_cases(sweep_file, out, executor, workers, scheduler, progress)


__all__ = ["compare_fronts", "pick_design", "run_sweep", "write_report"]
