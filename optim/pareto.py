"""Pareto utilities: sense conversion, non-dominance and hypervolume (via moocore).

All functions take objective matrices in *minimisation* form; :func:`to_minimisation` converts
a matrix in natural sense (maximised objectives positive) using the objectives' senses.
"""

from __future__ import annotations

from collections.abc import Sequence

import moocore
import numpy as np
from numpy.typing import NDArray


def sense_signs(senses: Sequence[str]) -> NDArray[np.float64]:
    """+1 for a minimised objective, −1 for a maximised one."""
    return np.array([1.0 if s == "min" else -1.0 for s in senses])


def to_minimisation(F: NDArray[np.float64], senses: Sequence[str]) -> NDArray[np.float64]:
    """Objectives in natural sense → minimisation form (maximised columns negated)."""
    return np.asarray(F, dtype=float) * sense_signs(senses)


def non_dominated_mask(F_min: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Rows of ``F_min`` not dominated by any other row (duplicates are all kept)."""
    F_min = np.asarray(F_min, dtype=float)
    if F_min.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    return np.asarray(moocore.is_nondominated(F_min, keep_weakly=True), dtype=bool)


def reference_point(fronts: Sequence[NDArray[np.float64]], margin: float = 0.1) -> NDArray[np.float64] | None:
    """A hypervolume reference point for a set of fronts (minimisation form).

    The nadir of the union pushed out by ``margin`` of the union's range in each objective (or of
    the magnitude where the range is zero). ``None`` when the fronts are all empty.
    """
    stacked = [np.asarray(f, dtype=float) for f in fronts if len(f)]
    if not stacked:
        return None
    union = np.vstack(stacked)
    nadir, ideal = union.max(axis=0), union.min(axis=0)
    span = np.where(nadir > ideal, nadir - ideal, np.maximum(np.abs(nadir), 1.0))
    return nadir + margin * span


def normalised_hypervolume(
    F_min: NDArray[np.float64], ideal: NDArray[np.float64], reference: NDArray[np.float64]
) -> float:
    """Hypervolume of ``F_min`` in the box [ideal, reference] scaled to the unit cube (0…1)."""
    F_min = np.asarray(F_min, dtype=float)
    if F_min.shape[0] == 0:
        return 0.0
    scale = np.where(reference > ideal, reference - ideal, 1.0)
    scaled = (F_min - ideal) / scale
    inside = np.all(scaled < 1.0, axis=1)
    if not np.any(inside):
        return 0.0
    return float(moocore.hypervolume(scaled[inside], ref=np.ones(F_min.shape[1])))


def standing_against_front(
    point: NDArray[np.float64],
    front: NDArray[np.float64],
    names: Sequence[str],
    senses: Sequence[str],
    feasible: bool = True,
) -> str:
    """One sentence on where a design stands against a front (both in natural sense).

    If front designs dominate it, the one improving *every* objective by the largest common
    relative margin is named with its improvements; otherwise the smallest relative worsening
    the nearest front design would need to dominate it.
    """
    signs = sense_signs(senses)
    p, P = np.asarray(point, float) * signs, np.asarray(front, float) * signs
    scale = np.where(np.abs(p) > 0, np.abs(p), 1.0)
    improvement = (p - P) / scale  # > 0: the front design is better in that objective
    dominating = np.all(improvement >= 0, axis=1) & np.any(improvement > 0, axis=1)
    prefix = "" if feasible else "(the design is infeasible) "
    if np.any(dominating):
        margins = np.min(improvement, axis=1)
        best = int(np.argmax(np.where(dominating, margins, -np.inf)))
        change = (np.asarray(front, float)[best] - np.asarray(point, float)) / scale  # natural sense
        parts = ", ".join(
            f"{n} {front[best, k]:.4g} vs {point[k]:.4g} ({change[k] * 100:+.1f} %)" for k, n in enumerate(names)
        )
        return (f"{prefix}dominated by {int(dominating.sum())} of {len(P)} front designs; the best of them "
                f"(row {best}) improves every objective by at least {margins[best] * 100:.1f} %: {parts}")
    same = np.flatnonzero(np.all(P == p, axis=1))
    if len(same):  # e.g. a design picked from this front (optim pick): it is one of its points
        return f"{prefix}on the front: its objectives are those of row {int(same[0])} of {len(P)}"
    shortfall = np.max(-improvement, axis=1)  # how much worse the front design is in its worst objective
    nearest = int(np.argmin(shortfall))
    return (f"{prefix}not dominated by any of {len(P)} front designs; the nearest (row {nearest}) is worse by "
            f"{shortfall[nearest] * 100:.1f} % in its worst objective")
