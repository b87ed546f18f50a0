"""One run of a validated config: the run directory, the solver, the files (used by `run` and `sweep`)."""

from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from optim import interrupts
from optim.assembly import Assembled
from optim.atomic import check_write_target
from optim.checkpoint import CHECKPOINT, JOURNAL, Checkpoint
from optim.errors import InputError
from optim.os_errors import RunStopped, describe_os_error
from optim.results import (
    CONFIG_YAML,
    HISTORY_CSV,
    PARETO_CSV,
    RUN_JSON,
    atomic_write_text,
    check_config_unedited,
    config_file_text,
    new_run_directory,
    write_run,
)
from optim.solvers import solve
from optim.solvers.base import ProgressCallback, Result


@functools.cache
def _config_dumper():
    import yaml

    from optim.config import ConfigLoader

    class Dumper(yaml.SafeDumper):
        """PyYAML's safe dumper resolving plain scalars as the config loader does: a string the loader would
        read as a number (``"1e5"``) is written quoted, so config.yaml reads back to the same values."""

    Dumper.yaml_implicit_resolvers = {key: list(value) for key, value in ConfigLoader.yaml_implicit_resolvers.items()}
    return Dumper


def resolved_config_yaml(loaded: Assembled, problem) -> str:
    """The config with every default filled in: running it again reproduces the run."""
    import yaml

    data = loaded.config.model_dump(mode="json")
    data["problem"]["parameters"] = problem.parameters.model_dump(mode="json")
    data["problem"]["variables"] = {v.name: [v.lower, v.upper] for v in problem.variables}
    data["problem"]["objectives"] = problem.objective_names
    data["problem"]["constraints"] = {
        c.name: c.name in problem.constraint_names for c in problem.all_constraints
    }
    spec = problem.robust_spec
    if spec is not None:  # the tolerances as read (a file relative to the config would not be beside config.yaml)
        data["robust"]["tolerances"] = {t.name: {"distribution": t.distribution,
                                                 ("sigma" if t.distribution == "normal" else "half_width"): t.width}
                                        for t in spec.inputs}
        data["robust"]["description"] = spec.description
    return yaml.dump(data, Dumper=_config_dumper(), sort_keys=False, default_flow_style=None, allow_unicode=True)


def execute_run(
    loaded: Assembled,
    out: Path | None = None,
    progress: ProgressCallback | None = None,
    verbose: bool = False,
    started: float | None = None,
    announce: Callable[[Path], None] | None = None,
    resume: Path | None = None,
    force: bool = False,
) -> tuple[Path, Result, dict]:
    """Solve ``loaded`` and write its run directory; return (directory, result, run.json content).

    The resolved config is written first, run.json last: a directory without run.json is a run
    that was killed. A stop (Ctrl-C, SIGTERM) at any moment leaves either no directory (before it was made)
    or one whose run.json says ``"status": "interrupted"``: the directory is made with its config.yaml
    and the files are written under :func:`optim.interrupts.deferred`, and a stop before the solver
    returned anything (while it was still setting up) is written as an interrupted run that found nothing
    yet (:func:`stopped_before_result`), which ``--resume`` continues. With ``resume`` (a run directory whose
    config was loaded), the solver
    continues from the directory's checkpoint and rewrites its result files; its config.yaml must be
    the one the run started with. A checkpoint written under other library versions is refused as bad input, since the
    resumed run would not be the uninterrupted one; ``force`` resumes anyway, with a one-line
    warning on stderr, and run.json records the checkpoint's versions as ``resumed_from_versions``.
    """
    started = time.time() if started is None else started
    problem = runnable_problem(loaded)
    resolved = resolved_config_yaml(loaded, problem)
    extra = None
    if resume is None:
        with interrupts.deferred():  # the directory is made with its config.yaml, or not at all
            run_dir = new_run_directory(Path(loaded.config.output.root), loaded.run_name, out)
            atomic_write_text(run_dir / CONFIG_YAML, config_file_text(resolved))
    else:
        run_dir = Path(resume)
        _check_rewritable(run_dir)
        check_config_unedited(run_dir)
        from optim.run_directory import check_checkpoint_header

        check_checkpoint_header(run_dir)  # a header too long, too deep or of other keys: one line, nothing loaded
    # from here the directory exists: whatever stops the run, run.json is written (the solver alone is interruptible)
    with interrupts.deferred():
        checkpoint = Checkpoint(run_dir / CHECKPOINT)
        if resume is not None:
            difference = checkpoint.version_difference()
            if difference is not None:
                if not force:
                    raise InputError(f"--resume {run_dir}: {difference} (--force resumes anyway)")
                print(f"warning: --resume {run_dir}: {difference}; resuming anyway (--force)", file=sys.stderr,
                      flush=True)
                extra = {"resumed_from_versions": checkpoint.versions}
        if announce is not None:
            announce(run_dir)
        settings = loaded.config.algorithm
        try:
            result = _interruptible_solve(problem, settings, progress, verbose, checkpoint)
            info = write_run(run_dir, problem, result, resolved, settings.seed, started, extra)
        except OSError as exc:  # a full disk, a directory made read-only: stop, saying what is kept
            raise RunStopped(_stopped_message(exc, run_dir)) from exc
        if not result.partial:
            checkpoint.remove()
    print_warnings(result)
    return run_dir, result, info


def _interruptible_solve(problem, settings, progress: ProgressCallback | None, verbose: bool,
                         checkpoint: Checkpoint) -> Result:
    """The solver's result; :func:`stopped_before_result` if a stop came before the solver returned one.

    The solvers turn a stop during their steps into a partial result; one during their setup (building
    the NLP, restoring a checkpoint, a stop asked for while the run directory was made) leaves them by
    KeyboardInterrupt, caught here, so that the caller still writes run.json. So does an exception the stop
    raised: a signal that lands while a solver imports a C extension on first use (the hybrid's scipy.stats, whose
    HiGHS module then fails with ``ImportError: initialization failed``, raised from the KeyboardInterrupt).
    """
    result: Result | None = None
    try:
        with interrupts.raising():
            result = solve(problem, settings, progress, verbose=verbose, checkpoint=checkpoint)
    except KeyboardInterrupt:
        pass
    except Exception as exc:
        if not interrupts.carries_interrupt(exc):
            raise
    return verified_front(problem, stopped_before_result(problem) if result is None else result, progress)


def verified_front(problem, result: Result, progress: ProgressCallback | None = None) -> Result:
    """The result with the problem's columns beside its front designs (a robust run's Monte Carlo verification).

    A stop during the verification leaves the run interrupted (its checkpoint kept, so ``--resume`` finishes it),
    its front written with the nominal columns alone.
    """
    if problem.robust_spec is None:
        return result
    if not result.partial and len(result.X) and progress is not None:
        print(f"verifying the {len(result.X)} front designs by Monte Carlo ({problem.robust_spec.samples} samples "
              "of the tolerances each)", file=sys.stderr, flush=True)
    try:
        with interrupts.raising():
            columns, document = problem.front_verification(result.X, result.partial)
    except KeyboardInterrupt:
        columns, document = problem.front_verification(result.X, partial=True)
        result.partial, result.success, result.status = True, False, "interrupted"
        result.message = "interrupted while the front was verified; --resume finishes the run"
    result.columns = columns
    result.extra = {**result.extra, "robust": document}
    return result


def stopped_before_result(problem) -> Result:
    """The result of a run stopped before its solver returned one: nothing found yet, to be resumed.

    Its front is empty (pareto.csv holds the header alone) and so is its history; a checkpoint the
    run saved before (a resumed run) is kept, so ``--resume`` continues from it as from any stop.
    """
    return Result(
        X=np.zeros((0, problem.n_var)), F=np.zeros((0, problem.n_obj)), G=np.zeros((0, problem.n_constr)),
        history=[], success=False, status="interrupted", partial=True, n_eval=0, n_gen=0,
        message="interrupted before the solver returned a result (nothing found yet); --resume continues the run",
        timings_s={"evaluation": 0.0, "solver": 0.0},
    )


def _check_rewritable(run_dir: Path) -> None:
    """Refuse (before anything is solved) to resume a run directory whose files a resumed run rewrites are not
    regular files it may write: a link planted there (``checkpoint.journal`` → elsewhere) would carry the writes
    outside the run directory (:func:`optim.atomic.check_write_target`)."""
    names = {CONFIG_YAML, PARETO_CSV, HISTORY_CSV, RUN_JSON, CHECKPOINT, JOURNAL}
    names |= {entry.name for entry in run_dir.iterdir() if entry.suffix in (".csv", ".json")}  # polish.csv …
    for name in sorted(names):
        check_write_target(run_dir / name, f"--resume {run_dir}: {name}")


def _stopped_message(exc: OSError, run_dir: Path) -> str:
    """The one line of a run stopped by an OS error: the cause, then what the run directory keeps."""
    if (run_dir / CHECKPOINT).is_file():
        kept = (f"the run stopped; {run_dir / CHECKPOINT} keeps its last saved state: once the cause is mended, "
                f"`optim run --resume {run_dir}` continues it")
    else:
        kept = f"the run stopped before it saved a state; `optim run {run_dir / CONFIG_YAML}` starts it again"
    return f"{describe_os_error(exc)}; {kept}"


def runnable_problem(loaded: Assembled):
    """The config's problem, refused if it is an analysis problem (nothing to optimise)."""
    problem = loaded.problem
    if problem.is_analysis:
        raise InputError(f"{loaded.path}: problem '{problem.name}' has no design variables, so there is nothing to "
                         f"optimise; use `optim analyze {loaded.path}` or `optim evaluate {loaded.path}`")
    return problem


def run_in_memory(loaded: Assembled, progress: ProgressCallback | None = None, verbose: bool = False,
                  started: float | None = None) -> tuple[Result, dict, str]:
    """Solve ``loaded`` without a run directory (no checkpoint): (result, run.json content, resolved config)."""
    from optim.results import run_info

    started = time.time() if started is None else started
    problem = runnable_problem(loaded)
    settings = loaded.config.algorithm
    with interrupts.deferred():
        result = _interruptible_solve(problem, settings, progress, verbose, Checkpoint(None))
    print_warnings(result)
    return result, run_info(problem, result, settings.seed, started, 0.0), resolved_config_yaml(loaded, problem)


def print_warnings(result: Result) -> None:
    """The solver's warnings (run.json's ``warnings``: the NLP's optimum of an objective beaten elsewhere), one
    line each on stderr."""
    for line in result.extra.get("warnings", []):
        print(f"warning: {line}", file=sys.stderr, flush=True)
