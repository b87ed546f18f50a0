"""Exact tension feasibility of the FAST feed cabin: does *any* distribution within [t_min, t_max] hold a pose?

Zheng Y., Zhu W., Liu X. (2007), "Mechanism design of a wire-driven parallel suspension system for
the feed cabin of FAST", Journal of Huaqiao University (Natural Science) 28(3):345–349 — §2.2 (statics,
eq 1–3: ``Jᵀ F + W = 0``), §2.3 (the redundantly restrained RRPM with more than six cables). The question is
the wrench-feasibility test of Bosscher P., Riechel A. T., Ebert-Uphoff I. (2006), "Wrench-feasible
workspace generation for cable-driven robots", IEEE Transactions on Robotics 22(5):890–902, answered here
by a linear program.

Model
-----
For m > 6 cables the equilibria ``{t : S t + w = 0}`` (eq 2) form an (m − 6)-dimensional affine space. The
closed forms of :mod:`.tensions` pick one point of it, so a pose they report infeasible may still be held by
another distribution; the exact answer is whether that space meets the box [t_min, t_max]^m. Per pose, the
linear program (:func:`max_margin_distribution`)

    maximise μ   over (t, μ),   subject to   S t = −w,   t_min + μ ≤ t_i ≤ t_max − μ  (every cable i),

with μ free, asks for the distribution whose smallest distance to either bound, the *margin* μ, is largest.
This formulation was chosen over a phase-1 LP (minimise the sum of bound violations) because

- it is always feasible where ``S`` has rank 6: any equilibrium with μ = its own margin satisfies it, so no
  pose makes the LP infeasible, and it is bounded: μ ≤ (t_max − t_min)/2;
- the pose is held by some distribution iff μ* ≥ 0, and μ* is a number, not a yes/no: positive, the window
  could shrink by μ* at both ends; negative, it must widen by |μ*| at both ends before any distribution fits;
- the poses share no variable and the objective is the sum of their μ, so one block-diagonal sparse LP over
  many poses gives every pose its own optimum. HiGHS's time per pose is least for a few hundred poses per
  LP (:data:`POSES_PER_LP`) and grows beyond: stacking 200 poses costs about 0.13 ms per pose against
  2 ms for one LP per pose, and one LP of 86 500 poses (100 designs × the analysis grid) 8–17 times more
  per pose than chunks of 200 (8 cables, one core).

For m = 6 the equality fixes t = −S⁻¹w: the LP returns the unique solution and μ* is its margin. The LP is
used by ``optim analyze`` only, not as a constraint of the optimisation: at 0.13 ms per pose one NSGA-II
generation of configs/fast_cable_8.yaml (100 designs × 145 poses) would take about 2 s, against 4 s for
the whole run of 150 generations, and μ* is not a smooth function of the design for the NLP.

Numerics: tensions and the wrench are divided by t_max, so that HiGHS's absolute tolerances (set to
:data:`HIGHS_TOLERANCE`) are relative to the cable rating. Its solution satisfies the equality only to
about that tolerance, so the tensions are then projected onto ``S t + w = 0`` (least-norm correction
``−S⁺(S t + w)``, twice), which moves them by about 1e-10 t_max; the margin is that of the
projected tensions, which satisfy the statics to :data:`.tensions.EQUILIBRIUM_TOLERANCE` relative to |w|.
A pose is feasible when that margin is ≥ −:data:`MARGIN_TOLERANCE` t_max, so that a pose the closed form
holds with a zero margin is not lost to the LP's rounding. A pose whose S is not finite, or so singular
that no equilibrium exists, is infeasible with NaN tensions and margin; if any such pose makes a stacked
LP fail, the poses of that LP are solved one by one.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.optimize import linprog

from .tensions import EQUILIBRIUM_TOLERANCE, toward_equilibrium, unbalanced_wrench

#: HiGHS's primal and dual feasibility tolerances, on tensions in units of t_max (its default is 1e-7)
HIGHS_TOLERANCE = 1e-10
#: a margin above −this × t_max counts as zero (LP tolerance and projection move tensions by ~1e-10 t_max)
MARGIN_TOLERANCE = 1e-9
#: poses per stacked LP: HiGHS per pose 0.30 ms at 10, 0.13 ms at 200, 0.16 ms at 1000, 0.24 ms at 4000
#: (8 cables, one core); the module docstring says why not one LP for all
POSES_PER_LP = 200


class Distribution(NamedTuple):
    """The largest-margin tension distribution of each pose (:func:`max_margin_distribution`)."""

    #: (P, m) [N] tensions with ``S t + w = 0``; NaN where no equilibrium exists
    tensions: NDArray[np.float64]
    #: (P,) [N] their smallest distance to t_min or t_max (< 0: a bound violated by that much); NaN as above
    margin: NDArray[np.float64]
    #: (P,) some distribution within [t_min, t_max] holds the pose
    feasible: NDArray[np.bool_]


def _stacked_lp(S: NDArray[np.float64], w: NDArray[np.float64], t_min: float, t_max: float):
    """The per-pose LPs of the module docstring as one block-diagonal LP, scaled by t_max; (c, A_ub, b_ub, A_eq, b_eq).

    Variables pose by pose: (t_1 … t_m, μ), m + 1 per pose.
    """
    P, rows, m = S.shape
    width = m + 1
    pose = np.arange(P)
    # S t = −w: pose k's rows 6k … 6k + 5, its tension columns (m + 1)k … (m + 1)k + m − 1
    eq_row = (pose[:, None, None] * rows + np.arange(rows)[None, :, None]) + np.zeros((1, 1, m), int)
    eq_col = (pose[:, None, None] * width + np.arange(m)[None, None, :]) + np.zeros((1, rows, 1), int)
    A_eq = sp.csr_array((S.ravel(), (eq_row.ravel(), eq_col.ravel())), shape=(P * rows, P * width))
    # −t_i + μ ≤ −t_min and t_i + μ ≤ t_max: 2m rows per pose, each with one tension and the pose's μ
    ub_row = pose[:, None] * 2 * m + np.arange(2 * m)[None, :]
    tension_col = pose[:, None] * width + np.tile(np.arange(m), 2)[None, :]
    margin_col = np.broadcast_to(pose[:, None] * width + m, ub_row.shape)
    sign = np.broadcast_to(np.r_[-np.ones(m), np.ones(m)], ub_row.shape)
    A_ub = sp.csr_array((np.r_[sign.ravel(), np.ones(ub_row.size)],
                         (np.r_[ub_row.ravel(), ub_row.ravel()], np.r_[tension_col.ravel(), margin_col.ravel()])),
                        shape=(P * 2 * m, P * width))
    b_ub = np.tile(np.r_[np.full(m, -t_min / t_max), np.ones(m)], P)
    c = np.tile(np.r_[np.zeros(m), -1.0], P)  # linprog minimises: −Σ μ
    return c, A_ub, b_ub, A_eq, -(w / t_max).ravel()


def _solve(S, w, t_min, t_max) -> NDArray[np.float64] | None:
    """Scaled tensions (P, m) of the stacked LP, or None when HiGHS finds no optimum (some pose has no equilibrium)."""
    c, A_ub, b_ub, A_eq, b_eq = _stacked_lp(S, w, t_min, t_max)
    result = linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=(None, None), method="highs",
                     options={"primal_feasibility_tolerance": HIGHS_TOLERANCE,
                              "dual_feasibility_tolerance": HIGHS_TOLERANCE})
    if result.status != 0:
        return None
    return result.x.reshape(S.shape[0], S.shape[2] + 1)[:, :-1]


def _project_onto_equilibrium(S, w, t):
    """``t − S⁺(S t + w)``: the nearest tensions with ``S t + w = 0``; twice, for the rounding of the first.

    The pseudo-inverse (``Sᵀ(S Sᵀ)⁻¹`` for rank 6) also takes a rank-deficient S, whose S Sᵀ cannot be solved.
    """
    pinv = np.linalg.pinv(S)
    for _ in range(2):
        t = toward_equilibrium(pinv, S, t, w)
    return t


def max_margin_distribution(S: NDArray[np.float64], w: NDArray[np.float64], t_min: float, t_max: float
                            ) -> Distribution:
    """For each pose, the tension distribution with the largest margin to [t_min, t_max], and whether it is ≥ 0.

    Parameters
    ----------
    S : (P, 6, m) structure matrices ``[u_i; b_i × u_i]`` (eq 3; force rows dimensionless, moment rows [m])
    w : (P, 6) wrenches on the cabin [N, N·m]
    t_min, t_max : tension limits [N], 0 ≤ t_min < t_max

    Returns
    -------
    Distribution
        ``tensions`` (P, m) [N] and ``margin`` (P,) [N] of the LP of the module docstring (one HiGHS call
        per :data:`POSES_PER_LP` poses), ``feasible`` (P,) where ``margin ≥ −MARGIN_TOLERANCE · t_max``. The
        tensions satisfy ``S t + w = 0`` to EQUILIBRIUM_TOLERANCE relative to |w|. At a vertex of the LP
        several cables sit at t_min + μ* or t_max − μ*; for m > 6 the distribution is one of the
        largest-margin ones, not unique.
    """
    S = np.asarray(S, dtype=float)
    w = np.asarray(w, dtype=float)
    P, _, m = S.shape
    tensions = np.full((P, m), np.nan)
    finite = np.all(np.isfinite(S.reshape(P, -1)), axis=1) & np.all(np.isfinite(w), axis=1)
    solvable = np.flatnonzero(finite)
    for start in range(0, len(solvable), POSES_PER_LP):
        chunk = solvable[start:start + POSES_PER_LP]
        scaled = _solve(S[chunk], w[chunk], t_min, t_max)
        if scaled is not None:
            tensions[chunk] = scaled
            continue
        # a pose with a (nearly) singular S and no equilibrium makes its whole stacked LP infeasible
        for k in chunk:
            one = _solve(S[k:k + 1], w[k:k + 1], t_min, t_max)
            if one is not None:
                tensions[k] = one[0]
    solved = np.flatnonzero(np.all(np.isfinite(tensions), axis=1))
    tensions[solved] = _project_onto_equilibrium(S[solved], w[solved] / t_max, tensions[solved]) * t_max
    residual = np.linalg.norm(unbalanced_wrench(S, np.nan_to_num(tensions), w), axis=1)
    # relative to |w|, or to t_min for a pose without load, where |w| = 0
    off_equilibrium = ~(residual <= EQUILIBRIUM_TOLERANCE * np.maximum(np.linalg.norm(w, axis=1), t_min))
    tensions[off_equilibrium] = np.nan
    margin = np.minimum(tensions - t_min, t_max - tensions).min(axis=1)
    feasible = np.isfinite(margin) & (np.nan_to_num(margin, nan=-np.inf) >= -MARGIN_TOLERANCE * t_max)
    return Distribution(tensions, margin, feasible)
