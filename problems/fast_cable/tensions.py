"""Tension distribution of the FAST feed cabin: cable tensions that hold the wrench on the cabin.

Zheng Y., Zhu W., Liu X. (2007), "Mechanism design of a wire-driven parallel suspension system for
the feed cabin of FAST", Journal of Huaqiao University (Natural Science) 28(3):345–349 — §2.2 (statics,
eq 1–3: ``Jᵀ F + W = 0``), §2.3 (the six-cable IRPM and the redundantly restrained RRPM with more cables).

Model
-----
The structure matrix ``S`` (6×m, columns ``[u_i; b_i × u_i]``, eq 3; built in :mod:`.geometry`) and the
wrench ``w`` on the cabin fix the equilibrium ``S t + w = 0`` (eq 2) of the m cable tensions ``t``. A cable
cannot push: a tension below ``t_min`` (or above ``t_max``) means the layout cannot hold that pose. Nothing
here clips a tension; the problem reports it as failing.

- m = 6 (the paper's IRPM): ``t = −S⁻¹ w``, the unique solution (:func:`closed_form`).
- m > 6: the closed-form force distribution of Pott, Bruckmann & Mikelsons (2009, "Closed-form force
  distribution for parallel wire robots", Computational Kinematics, 25–34): the minimum-norm deviation
  from the mid tension, ``t = t_mid − S⁺ (w + S t_mid)``, ``S⁺ = Sᵀ(S Sᵀ)⁻¹``, ``t_mid = (t_min + t_max)/2``
  (:func:`closed_form`). It is smooth, so the numeric and the NLP paths share it.
- m > 6, numeric only: the *improved* closed form of Pott (2014, "An improved force distribution
  algorithm for over-constrained cable-driven parallel robots", Computational Kinematics, Mechanisms
  and Machine Science 15:139–146; :func:`improved_closed_form`): a cable whose closed-form tension leaves
  its bounds is fixed at the bound and the rest redistributed, at most m − 6 times. Its first step is the
  closed form and a pose where it finds nothing within the bounds keeps the closed form's tensions, so it
  finds a feasible distribution in more poses, never in fewer.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.typing import NDArray

#: relative residual ‖S t + w‖/‖w‖ above which a force distribution is not an equilibrium
EQUILIBRIUM_TOLERANCE = 1e-9


def unbalanced_wrench(S: NDArray[np.float64], t: NDArray[np.float64], w: NDArray[np.float64]) -> NDArray[np.float64]:
    """``S t + w`` of each pose (K, 6): what tensions ``t`` (K, m) leave of the wrench, 0 at equilibrium."""
    return np.einsum("kim,km->ki", S, t) + w


def toward_equilibrium(pinv: NDArray[np.float64], S: NDArray[np.float64], t: NDArray[np.float64],
                       w: NDArray[np.float64]) -> NDArray[np.float64]:
    """``t − S⁺(S t + w)`` of each pose, ``pinv`` the (K, m, 6) pseudo-inverse of the cables allowed to move."""
    return t - np.einsum("kmi,ki->km", pinv, unbalanced_wrench(S, t, w))


def closed_form(S, w, t_mid):
    """Tensions (m) [N] with ``S t + w = 0`` (CasADi): ``−S⁻¹w`` for m = 6, Pott's closed form about t_mid for m > 6.

    ``S`` (6×m) the structure matrix, ``w`` (6) the wrench on the cabin, ``t_mid`` the middle of the
    tension range [N] (unused for m = 6).
    """
    n_cables = S.shape[1]
    if n_cables == 6:
        return ca.solve(S, -w)
    mid = t_mid * ca.SX.ones(n_cables)
    return mid - S.T @ ca.solve(S @ S.T, w + S @ mid)


def improved_closed_form(S: NDArray[np.float64], w: NDArray[np.float64], t_min: float, t_max: float
                         ) -> NDArray[np.float64]:
    """Pott (2014)'s improved closed-form force distribution, batched over poses.

    ``S`` (K, 6, m), ``w`` (K, 6) → tensions (K, m) with ``S t + w = 0``. Start from the closed form about
    t_mid; while a free cable leaves [t_min, t_max] and fewer than m − 6 cables are fixed, fix the one
    furthest out at its bound and redistribute the rest. Where the tensions still leave the bounds the pose
    has no distribution this method finds: it is reported infeasible with the closed form's tensions
    (fixing cables can leave a nearly singular set whose tensions say nothing).
    """
    K, _, m = S.shape
    mid = 0.5 * (t_min + t_max)
    free = np.ones((K, m), bool)
    fixed = np.zeros((K, m))
    closed = None
    for _ in range(m - 6 + 1):
        base = np.where(free, mid, fixed)
        S_free = S * free[:, None, :]
        # a fixed cable stays at its bound: pinv's row of its zeroed column is zero only up to rounding, and
        # on some machines' LAPACK that rounding put a cable fixed at t_max 1e-11 N beyond it, a failed pose
        t = np.where(free, toward_equilibrium(np.linalg.pinv(S_free), S, base, w), fixed)
        closed = t if closed is None else closed
        excess = np.where(free, np.maximum(t_min - t, t - t_max), -np.inf)
        worst = np.argmax(excess, axis=1)
        can_fix = (excess[np.arange(K), worst] > 0) & (np.sum(~free, axis=1) < m - 6)
        if not np.any(can_fix):
            break
        rows = np.flatnonzero(can_fix)
        cols = worst[rows]
        fixed[rows, cols] = np.where(t[rows, cols] < t_min, t_min, t_max)
        free[rows, cols] = False
    # where no feasible distribution was found (out of bounds, or free cables left that no longer span the
    # wrench space, so that pinv gave a least-squares answer off equilibrium), report the closed form's tensions
    residual = np.linalg.norm(unbalanced_wrench(S, t, w), axis=1)
    failed = np.any((t < t_min) | (t > t_max), axis=1) | (residual > EQUILIBRIUM_TOLERANCE * np.linalg.norm(w, axis=1))
    t[failed] = closed[failed]
    return t
