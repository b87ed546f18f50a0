"""Solver adapters from the one Problem contract to the optimisers (DESIGN.md §1)."""

from __future__ import annotations

from collections.abc import Callable

from optim.config import NSGA2Settings
from optim.problem import Problem
from optim.solvers.base import ProgressCallback, Result


def solve(problem: Problem, settings: NSGA2Settings, progress: ProgressCallback | None = None) -> Result:
    """Run the solver ``settings.name`` on ``problem``."""
    solvers: dict[str, Callable[..., Result]] = {}
    from optim.solvers.nsga2 import solve_nsga2

    solvers["nsga2"] = solve_nsga2
    return solvers[settings.name](problem, settings, progress)


__all__ = ["Result", "solve"]
