"""The Python API: everything the command line does, from a script or a notebook.

Every function takes Python values (mappings, sequences, numbers, paths) and returns them; nothing
here prints. The command line is a thin layer over these functions: each of ``optim run``,
``evaluate``, ``pick``, ``report``, ``compare`` and ``sweep`` converts its arguments and calls
:func:`run`, :func:`evaluate_design`, :func:`pick_design`, :func:`write_report`,
:func:`compare_fronts` or :func:`run_sweep`, and only prints the answer and chooses the exit code.
Bad input raises the same :class:`~optim.errors.InputError` subclasses with the same one-line
messages as the CLI gives (the layers below name the options as the CLI spells them, e.g.
``--row``).

Examples
--------
>>> import optim
>>> small = {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}}
>>> result = optim.run("configs/qtt.yaml", small, seed=1)
>>> result.info["status"], list(result.pareto.columns[-2:])
('completed', ['g_h_B_le_h_PB', 'g_alpha_4_le_alpha_3'])
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from optim.api_studies import compare_fronts, pick_design, run_sweep, write_report
from optim.api_values import (
    callback,
    design_from,
    flag,
    mapping_from,
    names_from,
    optional_path,
    overflow_refused,
    overrides_from,
    path_from,
    whole_number,
    yaml_data,
)
from optim.assembly import Assembled, assemble, assemble_loaded
from optim.config import LoadedConfig, override_strings, validate_config
from optim.errors import InputError, InputTypeError, shown
from optim.problem import Problem
from optim.problem.margins import design_findings
from optim.solvers.base import Progress, ProgressCallback, Result

if TYPE_CHECKING:  # pandas is imported where a table is built or read, not on a run's way in
    import pandas as pd

ConfigLike = str | Path | Mapping[str, Any] | LoadedConfig | Assembled
Overrides = Mapping[str, Any] | Sequence[str] | None


def assemble_config(config: ConfigLike, overrides: Overrides = None, seed: int | None = None) -> Assembled:
    """A validated config and the problem it defines, as every other function here takes it.

    Parameters
    ----------
    config : str, Path, mapping, LoadedConfig or Assembled
        A YAML file (an example's name such as ``configs/qtt.yaml`` falls back to the packaged
        example where no such file exists), the YAML's content as a mapping, a loaded config, or an
        already assembled one (returned as it is when nothing is to be overridden).
    overrides : mapping or sequence of str, optional
        Config keys to change before validation: ``{"algorithm.pop_size": 40}`` (dotted key path →
        value), or the CLI's ``KEY.PATH=VALUE`` strings (the value read as YAML).
    seed : int, optional
        The solver's random seed (``algorithm.seed``), applied after ``overrides``.

    Returns
    -------
    Assembled
        ``.config`` the validated settings, ``.problem`` the :class:`~optim.problem.Problem`.

    Raises
    ------
    ConfigError
        A key, value or override the config schema or the problem refuses (one line naming the
        file, the key path, the value and what was expected).
    ConfigTypeError
        A value of the mapping or of ``overrides`` that a YAML config could not hold: bytes, a
        ``set``, a ``Fraction``, lists and mappings nested more than 64 deep
        (:func:`optim.api_values.yaml_data`).
    InputTypeError
        ``config`` of no form above, ``seed`` not an int (``1.5``, ``True``, ``"3"``).

    Examples
    --------
    >>> from optim.api import assemble_config
    >>> assembled = assemble_config("configs/qtt.yaml", {"algorithm.pop_size": 8}, seed=4)
    >>> assembled.config.algorithm.pop_size, assembled.config.algorithm.seed, assembled.problem.n_var
    (8, 4, 10)
    """
    extra = overrides_from(overrides) + ([f"algorithm.seed={whole_number(seed, 'seed')}"] if seed is not None else [])
    if isinstance(config, Assembled):
        if not extra:
            return config  # assembling again would build the same problem a second time
        config = config.loaded
    if isinstance(config, LoadedConfig):
        if not extra:
            return assemble_loaded(config)
        return assemble_loaded(validate_config(dict(config.raw), config.path, extra))
    if isinstance(config, Mapping):
        return assemble_loaded(validate_config(yaml_data(config, "<config>"), "<config>", extra))
    if not isinstance(config, str | os.PathLike):
        raise InputTypeError(f"config: got {shown(config)}, expected a config file's path (a str or a pathlib.Path), "
                             "a mapping of its content, a LoadedConfig or an Assembled")
    return assemble(path_from(config, "config"), extra)


@dataclass
class RunResult:
    """One solved config: the front, the history and the run's metadata, in memory until :meth:`save`.

    Attributes
    ----------
    problem : Problem
        The config's problem (its variables, objectives and constraints with units).
    result : optim.solvers.base.Result
        The solver's raw outcome: ``X``, ``F``, ``G`` arrays of the front, ``message``, ``partial``.
    info : dict
        What run.json holds: ``status`` (``completed``, ``failed`` or ``interrupted``), ``seed``,
        ``evaluations``, ``front_size``, ``wall_time_s`` (s), ``hypervolume``, ``versions``…
    config_yaml : str
        The resolved config, every default filled in (config.yaml without its header).
    directory : Path or None
        The run directory once written (``out=`` of :func:`run`, or :meth:`save`), else None.

    Examples
    --------
    >>> import optim
    >>> result = optim.run("configs/qtt.yaml", {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}},
    ...                    seed=1)
    >>> result.success, result.info["evaluations"], result.directory is None
    (True, 16, True)
    """

    problem: Problem
    result: Result
    info: dict[str, Any]
    config_yaml: str
    directory: Path | None = None
    _started: float = field(default=0.0, repr=False)

    @property
    def pareto(self) -> pd.DataFrame:
        """The feasible, non-dominated designs, as pareto.csv holds them.

        Returns
        -------
        pandas.DataFrame
            One row per design: the variables (in their units, e.g. ``r_B1_mm``), the objectives in
            their natural sense, then each constraint as ``g_<name>`` (≤ 0 is met).

        Examples
        --------
        >>> import optim
        >>> result = optim.run("configs/qtt.yaml", {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}},
        ...                    seed=1)
        >>> result.pareto[["max_leg_force_kN", "max_condition_number"]].round(2).values.tolist()
        [[29.68, 15.65], [32.94, 5.56]]
        """
        from optim.results import pareto_frame

        return pareto_frame(self.problem, self.result)

    @property
    def history(self) -> pd.DataFrame:
        """The solver's steps, as history.csv holds them.

        Returns
        -------
        pandas.DataFrame
            One row per generation (population solvers: ``generation``, ``evaluations``,
            ``feasible``, ``front_size``, ``best_<objective>``, ``hypervolume``) or per subproblem
            (``nlp``).

        Examples
        --------
        >>> import optim
        >>> result = optim.run("configs/qtt.yaml", {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}},
        ...                    seed=1)
        >>> result.history[["generation", "evaluations", "front_size"]].values.tolist()
        [[1, 8, 1], [2, 16, 2]]
        """
        import pandas as pd

        return pd.DataFrame(self.result.history)

    @property
    def tables(self) -> dict[str, pd.DataFrame]:
        """Further per-step tables of the solver, by the file name they are saved as.

        Returns
        -------
        dict of str to pandas.DataFrame
            E.g. the hybrid solver's ``polish.csv`` (one row per IPOPT polish); empty for NSGA-II.

        Examples
        --------
        >>> import optim
        >>> optim.run("configs/qtt.yaml", {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}}).tables
        {}
        """
        import pandas as pd

        return {name: pd.DataFrame(rows) for name, rows in self.result.tables.items()}

    @property
    def success(self) -> bool:
        """Whether the solver finished and found at least one feasible design.

        Returns
        -------
        bool
            False for a run that found nothing feasible, failed, or was interrupted.
        """
        return self.result.success

    def save(self, directory: str | Path) -> Path:
        """Write the run directory ``optim run`` writes: pareto.csv, history.csv, config.yaml, run.json.

        Parameters
        ----------
        directory : str or Path
            Must not exist or be empty: an earlier run is never overwritten. Created with its parents.

        Returns
        -------
        Path
            The directory, absolute (also :attr:`directory` from now on).

        Raises
        ------
        InputError
            ``directory`` exists and is not empty.

        Examples
        --------
        >>> import tempfile, optim
        >>> result = optim.run("configs/qtt.yaml", {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}})
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     sorted(path.name for path in result.save(f"{tmp}/mine").iterdir())
        ['config.yaml', 'history.csv', 'pareto.csv', 'run.json']
        """
        from optim.results import new_run_directory, write_run

        target = new_run_directory(Path("."), "", Path(directory)).resolve()
        # run.json as the run left it (its wall time, not the time until this save)
        self.info = write_run(target, self.problem, self.result, self.config_yaml, self.info.get("seed"),
                              self._started, {k: v for k, v in self.info.items() if k != "timings_s"})
        self.directory = target
        return target


def run(config: ConfigLike | None, overrides: Overrides = None, *, seed: int | None = None,
        out: str | Path | Literal[True] | None = None, resume: str | Path | None = None, force: bool = False,
        progress: ProgressCallback | None = None, verbose: bool = False,
        on_start: Callable[[Path], None] | None = None) -> RunResult:
    """Solve a config, in memory or into a run directory (``optim run``).

    Ctrl-C (or SIGTERM) stops the solver at its next step, IPOPT solves included: the result is
    then partial (``result.result.partial``, ``info["status"] == "interrupted"``) and a run
    directory can be resumed (:mod:`optim.interrupts`).

    Parameters
    ----------
    config : str, Path, mapping, LoadedConfig or Assembled
        The config (as :func:`assemble_config` takes it); None with ``resume``.
    overrides : mapping or sequence of str, optional
        Config keys to change, ``{"algorithm.pop_size": 40}`` (see :func:`assemble_config`).
    seed : int, optional
        The random seed (``algorithm.seed``).
    out : str, Path or True, optional
        Write the run directory while solving, checkpointed and resumable: that directory (it must
        not exist or be empty), or True for the config's own ``<output.root>/<output.name>/run-<time>``
        as ``optim run`` without ``--out``. Default: nothing is written (:meth:`RunResult.save` later).
    resume : str or Path, optional
        A run directory that was interrupted or killed: continue it from its checkpoint under its
        own config.yaml; the front is then the uninterrupted run's. Not with ``overrides``, ``seed``
        or ``out``.
    force : bool
        With ``resume``: resume even if the checkpoint was written under other library versions.
    progress : callable, optional
        Called with each solver step as a :class:`Progress` (its ``data`` the step's history row,
        its ``text`` the line the CLI prints).
    verbose : bool
        Let IPOPT print its iterations (``nlp`` and ``hybrid`` solvers).
    on_start : callable, optional
        Called with the run directory once it is made (or found, with ``resume``), before the
        solver starts; not called without a run directory.

    Returns
    -------
    RunResult
        The front, the history, run.json's content and, with ``out`` or ``resume``, the directory.

    Raises
    ------
    InputError
        A bad config or override, an ``out`` that is not empty, a ``resume`` that is no unfinished
        run directory, a config of an analysis problem (nothing to optimise), or parameters with
        which the model overflows (a length of 1e300 squared).
    InputTypeError
        An argument of the wrong type (``seed=1.5``, ``out=False``, ``progress="yes"``), or a config
        value YAML could not hold (:func:`assemble_config`).
    RunStopped
        An OS error (a full disk) stopped a run writing its directory; the message says what is kept.

    Examples
    --------
    >>> import tempfile, optim
    >>> small = {"algorithm.pop_size": 8, "algorithm.termination": {"n_gen": 2}}
    >>> steps = []
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     result = optim.run("configs/qtt.yaml", small, seed=1, out=f"{tmp}/run", progress=steps.append)
    ...     sorted(path.name for path in result.directory.iterdir())
    ['config.yaml', 'history.csv', 'pareto.csv', 'run.json']
    >>> result.info["front_size"], [step.data["evaluations"] for step in steps]
    (2, [8, 16])
    >>> print(result.info["message"])
    terminated after 2 generations, 16 evaluations
    """
    from optim import interrupts

    started = time.time()
    seed = None if seed is None else whole_number(seed, "seed")
    if out is not None and out is not True:
        if not isinstance(out, str | os.PathLike):
            raise InputTypeError(f"out: got {shown(out)}, expected a path (a str or a pathlib.Path), True or None")
        out = path_from(out, "out")
    resume = optional_path(resume, "resume")
    force, verbose = flag(force, "force"), flag(verbose, "verbose")
    progress, on_start = callback(progress, "progress"), callback(on_start, "on_start")
    if resume is not None:
        resume = _resumable(resume, config, overrides, seed, out)
        config = resume / "config.yaml" if config is None else config
    elif config is None:
        raise InputError("run: expected a config (or resume=RUN_DIR)")
    assembled = assemble_config(config, overrides, seed)
    with interrupts.handling(), overflow_refused(assembled.problem, assembled.path):
        if out is None and resume is None:
            from optim.runner import run_in_memory

            result, info, resolved = run_in_memory(assembled, progress, verbose, started)
            return RunResult(assembled.problem, result, info, resolved, None, started)
        from optim.runner import execute_run, resolved_config_yaml

        run_dir, result, info = execute_run(assembled, None if out is None or out is True else Path(out), progress,
                                            verbose, started, on_start, resume, force=force)
        return RunResult(assembled.problem, result, info, resolved_config_yaml(assembled, assembled.problem),
                         run_dir, started)


def _resumable(run_dir: Path, config: ConfigLike | None, overrides: Overrides, seed: int | None,
               out: object) -> Path:
    """``resume``'s run directory, checked: unfinished, and alone (its config.yaml fixes every setting)."""
    from optim.results import is_completed

    if overrides or seed is not None or out is not None:
        raise InputError(f"resume={run_dir}: give the run directory alone; its config.yaml fixes every setting "
                         "(no overrides, seed or out)")
    own = run_dir / "config.yaml"
    if not own.is_file():
        raise InputError(f"resume={run_dir}: not a run directory (no config.yaml)")
    if is_completed(run_dir):
        raise InputError(f"resume={run_dir}: the run is already completed; nothing to resume")
    given = config.path if isinstance(config, Assembled | LoadedConfig) else config
    if given is not None and (isinstance(given, Mapping) or Path(given).resolve() != own.resolve()):
        raise InputError(f"resume={run_dir}: config must be None or {own}, which fixes every setting of the run")
    return run_dir


def evaluate_design(config: ConfigLike, design: Mapping[str, float] | str | Path | None = None,
                    overrides: Overrides = None) -> dict[str, Any]:
    """Objectives, constraints and feasibility of one design, by the code the solvers use (``optim evaluate``).

    Parameters
    ----------
    config : str, Path, mapping, LoadedConfig or Assembled
        The config whose problem evaluates the design (as :func:`assemble_config` takes it).
    design : mapping or str or Path, optional
        Every design variable by name in its unit (``{"r_B1_mm": 2709.15, …}``, within its bounds),
        or a design file written by :func:`pick_design`. Default: the config's
        ``problem.reference_design`` (none for a problem without design variables).
    overrides : mapping or sequence of str, optional
        Config keys to change first (see :func:`assemble_config`).

    Returns
    -------
    dict
        ``design`` (the variables by name), ``objectives`` (natural sense, in their units; NaN where
        the model is not evaluable), ``constraints`` (``g`` by name, ≤ 0 is met), ``feasible``
        (bool), ``worst_cases`` (by objective or constraint: ``value``, ``operating_point`` by name,
        ``term``, where the value is reached, and ``ties``/``tied_with``, the other entries that reach it;
        :meth:`optim.problem.Problem.worst_cases`) and ``margins``
        (``variables`` within 1 % of a bound, ``constraints`` with −0.02 ≤ g ≤ 0, each with its
        ``message``; :mod:`optim.problem.margins`): what ``optim evaluate --json`` prints.

    Raises
    ------
    InputError
        An unknown, missing, non-finite or out-of-bounds variable, an unreadable design file, no
        design where the config has no reference design, or parameters with which the model
        overflows.

    Examples
    --------
    >>> import optim
    >>> evaluated = optim.evaluate_design("configs/qtt.yaml")
    >>> evaluated["design"]["r_B1_mm"], evaluated["feasible"]
    (2709.15, True)
    >>> {name: round(value, 2) for name, value in evaluated["objectives"].items()}
    {'max_leg_force_kN': 22.63, 'max_condition_number': 3.29}

    Where the largest leg force is reached, and what presses against a limit (Table 3's α₁ is on its 5° bound):

    >>> worst = evaluated["worst_cases"]["max_leg_force_kN"]
    >>> worst["value"] == evaluated["objectives"]["max_leg_force_kN"]
    True
    >>> worst["term"], worst["operating_point"]["elevation_deg"], worst["operating_point"]["x_mm"]
    ('leg 6 (pull)', 5.0, -300.0)
    >>> print(evaluated["margins"]["variables"]["alpha_1_deg"]["message"])  # doctest: +NORMALIZE_WHITESPACE
    alpha_1_deg at its lower bound (5 deg, on it): the design wants a smaller α1;
    widen problem.variables.alpha_1_deg if the mechanism allows

    Half the config's 4000 kg payload, half the largest leg force (the forces are linear in it):

    >>> lighter = optim.evaluate_design("configs/qtt.yaml", overrides={"problem.parameters.payload_mass_kg": 2000.0})
    >>> round(lighter["objectives"]["max_leg_force_kN"], 2)
    11.32
    """
    assembled = assemble_config(config, overrides)
    problem = assembled.problem
    chosen = design_from(design, problem, assembled.path)
    with overflow_refused(problem, assembled.path):
        objectives, constraints, feasible = problem.evaluate_design(chosen)
    return {"design": chosen, "objectives": objectives, "constraints": constraints, "feasible": feasible,
            **design_findings(problem, chosen, constraints)}


def load_problem(name: str | type[Problem], parameters: Mapping[str, Any] | None = None, *,
                 objectives: Sequence[str] | None = None, constraints: Mapping[str, bool] | None = None,
                 bounds: Mapping[str, tuple[float, float]] | None = None,
                 reference_design: Mapping[str, float] | None = None) -> Problem:
    """A problem without a config file, its config sections as arguments.

    Parameters
    ----------
    name : str or Problem subclass
        A registered name (``optim list``), a ``module:Class`` path, or the class itself.
    parameters : mapping, optional
        ``problem.parameters``, validated as in a config (unknown keys refused).
    objectives : sequence of str, optional
        The active objectives (default: the problem's defaults).
    constraints : mapping of str to bool, optional
        Constraints switched on or off by name.
    bounds : mapping of str to (float, float), optional
        ``[lower, upper]`` of design variables by name, in their units.
    reference_design : mapping of str to float, optional
        A design by name, as ``problem.reference_design``.

    Returns
    -------
    Problem
        Its ``evaluate(X)`` takes an array of designs, ``evaluate_design`` one design by name.

    Raises
    ------
    ConfigError
        An unknown problem, parameter, objective, constraint or variable, or a bad value (bounds
        with lower ≥ upper among them).
    InputTypeError
        An argument of the wrong type: ``name`` bytes, ``objectives`` a ``set`` (its order follows
        the hash seed) or a str, a mapping holding what YAML could not (a ``Fraction``, bytes).

    Examples
    --------
    >>> import optim
    >>> from optim.problems.qtt import TABLE_3_DESIGN
    >>> problem = optim.load_problem("qtt", parameters={"payload_mass_kg": 3500.0})
    >>> problem.objective_names
    ['max_leg_force_kN', 'max_condition_number']
    >>> objectives, constraints, feasible = problem.evaluate_design(TABLE_3_DESIGN)
    >>> round(objectives["max_leg_force_kN"], 1), feasible
    (19.8, True)
    """
    from optim.registry import check_declarations, resolve_problem_class

    if isinstance(name, type) and not issubclass(name, Problem) or not isinstance(name, str | type):
        raise InputTypeError(f"name: got {shown(name)}, expected a registered problem name (a str), a 'module:Class' "
                             "path or a Problem subclass")
    parameters, bounds = mapping_from(parameters, "parameters"), mapping_from(bounds, "bounds")
    constraints, reference_design = mapping_from(constraints, "constraints"), mapping_from(reference_design,
                                                                                           "reference_design")
    objectives = names_from(objectives, "objectives")
    if isinstance(name, type):
        check_declarations(name)
        cls = name
    else:
        cls = resolve_problem_class(name, "<python>")
    return cls(parameters, bounds=bounds, objectives=objectives, constraints=constraints,
               reference_design=reference_design, source="<python>")


def to_pymoo(problem: Problem):
    """A problem as a :class:`pymoo.core.problem.Problem`, for any pymoo algorithm.

    Parameters
    ----------
    problem : Problem
        E.g. from :func:`load_problem` or ``RunResult.problem``.

    Returns
    -------
    pymoo.core.problem.Problem
        Every objective minimised (a maximised one negated), constraints ``G ≤ 0``, the variables'
        bounds as ``xl`` and ``xu``.

    Examples
    --------
    >>> import optim
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2
    >>> from pymoo.optimize import minimize
    >>> pymoo_problem = optim.to_pymoo(optim.load_problem("qtt"))
    >>> pymoo_problem.n_var, pymoo_problem.n_obj
    (10, 2)
    >>> minimize(pymoo_problem, NSGA2(pop_size=8), ("n_gen", 2), seed=1).F.shape[1]
    2
    """
    return problem.to_pymoo()


__all__ = ["Progress", "RunResult", "assemble_config", "compare_fronts", "evaluate_design", "load_problem",
           "override_strings", "pick_design", "run", "run_sweep", "to_pymoo", "write_report"]
#: the examples doctest runs for this module (``tests/test_doctests.py``): its own, and those of the API's functions
#: and classes defined beside it
__test__ = {"Progress": Progress, "compare_fronts": compare_fronts, "pick_design": pick_design,
            "run_sweep": run_sweep, "write_report": write_report}
