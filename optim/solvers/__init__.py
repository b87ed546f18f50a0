"""Solver adapters from the one Problem contract to the optimisers (DESIGN.md §1)."""

from __future__ import annotations

import contextlib
import os
import sys

from optim.config import LoadedConfig
from optim.errors import ConfigError, did_you_mean, one_of
from optim.problem import Problem
from optim.solvers.base import ProgressCallback, Result

#: solvers that differentiate the model (they need ``Problem.symbolic_terms`` and smooth objectives)
GRADIENT_SOLVERS = ("nlp", "hybrid")


def solve(problem: Problem, settings, progress: ProgressCallback | None = None, verbose: bool = False,
          checkpoint=None) -> Result:
    """Run the solver ``settings.name`` on ``problem`` (resuming from ``checkpoint`` if it holds a state)."""
    if settings.name == "nsga2":
        from optim.solvers.nsga2 import solve_nsga2

        return solve_nsga2(problem, settings, progress, checkpoint)
    if settings.name == "nlp":
        from optim.solvers.nlp import solve_nlp

        return solve_nlp(problem, settings, progress, verbose, checkpoint)
    if settings.name == "hybrid":
        from optim.solvers.hybrid import solve_hybrid

        return solve_hybrid(problem, settings, progress, verbose, checkpoint)
    raise ValueError(f"unknown solver '{settings.name}'")  # the config's discriminator prevents this


def check_compatible(loaded: LoadedConfig) -> None:
    """Refuse a config whose solver cannot handle its problem, naming what to use instead."""
    settings, problem, source = loaded.config.algorithm, loaded.problem, loaded.path
    if problem.n_var == 0:
        return  # an analysis problem: `run` refuses it (optim.cli), evaluate/analyze need no solver
    if settings.name not in GRADIENT_SOLVERS:
        return
    if not hasattr(problem, "symbolic_terms"):
        raise ConfigError(f"{source}: algorithm.name: got '{settings.name}', but problem '{problem.name}' has no "
                          "symbolic (CasADi) model to differentiate; expected 'nsga2'")
    for objective in problem.objectives:
        alternative = problem.non_smooth_objectives.get(objective.name)
        if alternative:
            raise ConfigError(
                f"{source}: problem.objectives: got '{objective.name}', which is not differentiable and the "
                f"'{settings.name}' solver needs smooth objectives; expected its smooth form '{alternative}'"
            )
    ipopt = settings.polish if settings.name == "hybrid" else settings
    keypath = "algorithm.polish.options" if settings.name == "hybrid" else "algorithm.options"
    check_ipopt_options(ipopt.options, f"{source}: {keypath}")
    primary = getattr(settings, "primary_objective", None)
    if primary is not None and primary not in problem.objective_names:
        raise ConfigError(
            f"{source}: algorithm.primary_objective: got '{primary}', expected one of the active objectives "
            f"{one_of(problem.objective_names)}{did_you_mean(primary, problem.objective_names)}"
        )


@contextlib.contextmanager
def native_output_silenced():
    """Send what compiled code writes to file descriptors 1 and 2 to /dev/null for a moment."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


def check_ipopt_options(options: dict[str, object], where: str) -> None:
    """Let IPOPT itself vet pass-through options on a one-variable NLP, so a typo fails before any run."""
    import re

    import casadi as ca

    x = ca.MX.sym("x")
    for name, value in options.items():
        try:
            with native_output_silenced():  # IPOPT prints its option help to the C stdout
                ca.nlpsol("option_check", "ipopt", {"x": x, "f": x * x},
                          {f"ipopt.{name}": value, "ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False})
        except RuntimeError as exc:
            reason = str(exc).strip().splitlines()[-1]
            reason = re.sub(r"^.*?\.cpp:\d+: ", "", reason)
            raise ConfigError(f"{where}.{name}: got {value!r}, IPOPT refuses it ({reason})") from None


__all__ = ["Result", "check_compatible", "solve"]
