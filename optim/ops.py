"""Array operations shared by the numeric (numpy) and symbolic (CasADi) paths.

An aggregate written once against ``xp`` — ``xp.where``, ``xp.sqrt``, ``xp.abs``, ``xp.log10``,
``xp.logical_and`` — runs on numpy arrays for the population-based solvers and on CasADi MX/SX for
the NLP, so the two can never disagree (DESIGN.md §3).
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np


def _numpy_mean_of_samples(values):
    """Per design (axis 0), the mean over every other axis."""
    values = np.asarray(values)
    return values.reshape(values.shape[0], -1).mean(axis=1)


def _casadi_mean_of_samples(values):
    """The mean of every entry of a CasADi matrix (one design)."""
    return ca.sum1(ca.vec(values)) / values.numel()


NUMPY = SimpleNamespace(
    where=np.where, sqrt=np.sqrt, abs=np.abs, log10=np.log10, logical_and=np.logical_and,
    mean_of_samples=_numpy_mean_of_samples,
)

CASADI = SimpleNamespace(
    where=ca.if_else, sqrt=ca.sqrt, abs=ca.fabs, log10=ca.log10, logical_and=ca.logic_and,
    mean_of_samples=_casadi_mean_of_samples,
)
