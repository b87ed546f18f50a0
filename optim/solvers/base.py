"""What every solver returns: a :class:`Result` (DESIGN.md §1)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

#: called by a solver with a progress line and, for lines that may be thinned out (generations),
#: their index; ``None`` = always show
ProgressCallback = Callable[[str, "int | None"], None]


@dataclass
class Result:
    """The outcome of a solver run.

    ``X``, ``F``, ``G`` hold the feasible, mutually non-dominated designs (F in natural sense, as
    :meth:`optim.problem.Problem.evaluate` returns it). A solver that stops early or finds nothing
    feasible returns a Result with ``success = False`` and a ``message``; it does not raise.
    """

    X: NDArray[np.float64]
    F: NDArray[np.float64]
    G: NDArray[np.float64]
    history: list[dict[str, float]]
    success: bool
    status: str
    message: str
    n_eval: int
    n_gen: int
    partial: bool = False
    timings_s: dict[str, float] = field(default_factory=dict)
    extra: dict[str, object] = field(default_factory=dict)
    #: further per-step tables written beside history.csv (file name → rows)
    tables: dict[str, list[dict[str, object]]] = field(default_factory=dict)
