"""Array operations shared by the numeric (numpy) and symbolic (CasADi) paths.

An aggregate written once against ``xp`` — ``xp.where``, ``xp.sqrt``, ``xp.abs``, ``xp.log10``,
``xp.logical_and`` — runs on numpy arrays for the population-based solvers and on CasADi MX/SX for
the NLP, so the two can never disagree (DESIGN.md §3).
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np

NUMPY = SimpleNamespace(
    where=np.where, sqrt=np.sqrt, abs=np.abs, log10=np.log10, logical_and=np.logical_and,
)

CASADI = SimpleNamespace(
    where=ca.if_else, sqrt=ca.sqrt, abs=ca.fabs, log10=ca.log10, logical_and=ca.logic_and,
)
