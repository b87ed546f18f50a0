"""Solver adapters from the one Problem contract to the optimisers (DESIGN.md §1)."""

from __future__ import annotations

from optim.config import LoadedConfig
from optim.errors import ConfigError, did_you_mean, one_of
from optim.problem import Problem
from optim.solvers.base import ProgressCallback, Result

#: solvers that differentiate the model (they need ``Problem.symbolic_terms`` and smooth objectives)
GRADIENT_SOLVERS = ("nlp", "hybrid")


def solve(problem: Problem, settings, progress: ProgressCallback | None = None, verbose: bool = False) -> Result:
    """Run the solver ``settings.name`` on ``problem``."""
    if settings.name == "nsga2":
        from optim.solvers.nsga2 import solve_nsga2

        return solve_nsga2(problem, settings, progress)
    if settings.name == "nlp":
        from optim.solvers.nlp import solve_nlp

        return solve_nlp(problem, settings, progress, verbose)
    if settings.name == "hybrid":
        from optim.solvers.hybrid import solve_hybrid

        return solve_hybrid(problem, settings, progress, verbose)
    raise ValueError(f"unknown solver '{settings.name}'")  # the config's discriminator prevents this


def check_compatible(loaded: LoadedConfig) -> None:
    """Refuse a config whose solver cannot handle its problem, naming what to use instead."""
    settings, problem, source = loaded.config.algorithm, loaded.problem, loaded.path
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
    primary = getattr(settings, "primary_objective", None)
    if primary is not None and primary not in problem.objective_names:
        raise ConfigError(
            f"{source}: algorithm.primary_objective: got '{primary}', expected one of the active objectives "
            f"{one_of(problem.objective_names)}{did_you_mean(primary, problem.objective_names)}"
        )


__all__ = ["Result", "check_compatible", "solve"]
