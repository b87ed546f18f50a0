"""The honest baseline of issue 18: the QTT problem as a competent pymoo user writes it, in plain numpy.

:class:`QTTPeerProblem` is a :class:`pymoo.core.problem.Problem` whose ``_evaluate`` computes the
default objectives of ``configs/qtt.yaml`` — ``max_leg_force_kN`` and ``max_condition_number`` —
and its constraints for a whole population at once, vectorised over designs × poses × legs with no
Python loop over designs or poses, ``numpy.linalg.svd`` for the 2-norm condition number. It is
written from the paper's equations as the project reads them (Kazezkhan et al. 2023, RAA
23:095022; docs/design.md §8; the docstrings of problems/qtt.py and problems/platform.py), not
from the project's CasADi graph: from the project it takes only the inputs — the fixed parameters,
the sampled workspace poses, the bounds and the constraint switches of a ``QTTDimensionalProblem``.

The equations (SI inside; mm, deg and kN at the edges, as the config):

- attachment points (§5.1): B1,2 = r_B1(cos α1, ±sin α1, 0), B3,4 = r_B1(−cos α2, ∓sin α2, 0),
  B5,6 = (r_B2 cos α3, ∓r_B2 sin α3, h_B) (B6 the mirror of B5), P1,2 = r_P(cos α4, ±sin α4, 0),
  P3,4 = r_P(−cos α5, ∓sin α5, 0), P5,6 = r_P(−cos α6, ∓sin α6, 0);
- pose: platform centre q = (0, 0, h_PB) + (x, y, z), R = Rz(α)·Ry(β)·Rx(γ) (eq 2, corrected);
- inverse kinematics (eq 1): l_i n_i = q + R P_i − B_i; l0_i the same at the zero pose;
- statics (eq 5–7), moments about the platform centre: G = [n_i; (R P_i) × n_i] (columns),
  G f + w = 0, f > 0 compression; the payload's wrench at elevation φ is
  w(φ) = [m g ĝ; (R c) × m g ĝ] with ĝ = −(cos φ x_B + sin φ z_B) (90° = zenith, §3), so each leg
  force is f = a cos φ + b sin φ = ρ cos(φ − θ), and its largest |f| over [φ_lo, φ_hi] is exact:
  ρ = hypot(a, b) if θ + kπ falls in the interval, else the larger end value;
- homogenised Jacobian J_h = Gᵀ·diag(1, 1, 1, 1/L, 1/L, 1/L) (L the characteristic length,
  default r_P); κ₂ = σ_max/σ_min; the conditioning constraint uses the Frobenius measure
  κ_F = ‖J_h‖_F‖J_h⁻¹‖_F/6 = √(Σσ²·Σσ⁻²)/6 from the same singular values;
- constraints (eq 18 and §5.1.1), ``g ≤ 0`` feasible, normalised as the project does:
  1 − (l/l0)/r_min, (l/l0)/r_max − 1, log10(κ_F/κ_limit), lhs/rhs − 1 for each ordering.

Each objective and constraint is the worst over the sampled poses (and legs).

Undefined designs: a pose whose J_h has a non-finite entry or σ_min ≤ 1e-12 σ_max (the project's
rule in problems/platform.py) has no force distribution and no condition number. Such a design is
reported as ``problem.to_pymoo()`` reports it to pymoo: both objectives :data:`UNDEFINED_OBJECTIVE`
(``Problem.evaluate`` gives NaN there), the conditioning constraint
:data:`INVALID_DESIGN_VIOLATION`, as is any other constraint that is not finite (a zero-length leg).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from pymoo.core.problem import Problem

# the project's reporting conventions, not its model: how an undefined design is handed to pymoo, and when a
# Jacobian counts as singular (optim.pymoo_problem, optim.problem, problems/platform.py ``condition_numbers``)
from optim.problem import INVALID_DESIGN_VIOLATION
from optim.problems.platform import SINGULAR_RATIO
from optim.pymoo_problem import UNDEFINED_OBJECTIVE

MM, DEG, KN = 1e-3, np.pi / 180.0, 1e-3
OBJECTIVES = ("max_leg_force_kN", "max_condition_number")
#: (x, y) signs of the joints on their ring (§5.1): the angle of each joint's ring is [α1 α1 α2 α2 α3 α3] for B
B_SIGNS = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1], [1, -1], [1, 1]], dtype=float)
#: and [α4 α4 α5 α5 α6 α6] for P
P_SIGNS = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1], [-1, -1], [-1, 1]], dtype=float)


def rotations(alpha: NDArray, beta: NDArray, gamma: NDArray) -> NDArray:
    """R = Rz(α)·Ry(β)·Rx(γ) for arrays of angles: (…, 3, 3)."""
    c, s, one, zero = np.cos, np.sin, np.ones_like(alpha), np.zeros_like(alpha)
    Rz = np.stack([c(alpha), -s(alpha), zero, s(alpha), c(alpha), zero, zero, zero, one], -1)
    Ry = np.stack([c(beta), zero, s(beta), zero, one, zero, -s(beta), zero, c(beta)], -1)
    Rx = np.stack([one, zero, zero, zero, c(gamma), -s(gamma), zero, s(gamma), c(gamma)], -1)
    shape = (*np.shape(alpha), 3, 3)
    return Rz.reshape(shape) @ Ry.reshape(shape) @ Rx.reshape(shape)


def joints(radius: NDArray, angle: NDArray, height: NDArray, signs: NDArray) -> NDArray:
    """Joint points (n, 6, 3) on rings: radius, angle and height per design and joint (n, 6)."""
    return np.stack([signs[:, 0] * radius * np.cos(angle), signs[:, 1] * radius * np.sin(angle), height], -1)


def max_abs_over_elevation(a: NDArray, b: NDArray, lower: float, upper: float) -> NDArray:
    """Exact max over φ ∈ [lower, upper] of |a cos φ + b sin φ| = ρ|cos(φ − θ)|, elementwise.

    The peak ρ is reached where φ = θ + kπ; the interval (shorter than π) holds such a φ when
    (θ − lower) mod π ≤ upper − lower; otherwise the maximum is at an end.
    """
    inside = np.mod(np.arctan2(b, a) - lower, np.pi) <= upper - lower
    ends = np.maximum(np.abs(a * np.cos(lower) + b * np.sin(lower)), np.abs(a * np.cos(upper) + b * np.sin(upper)))
    return np.where(inside, np.hypot(a, b), ends)


class QTTPeerProblem(Problem):
    """The QTT dimensional problem of ``qtt`` (a ``QTTDimensionalProblem``; default: its defaults) for pymoo.

    Objectives and constraints are those active in ``qtt`` (the objectives must be among
    :data:`OBJECTIVES`), in its order; ``xl``/``xu`` its bounds (mm, deg).
    """

    def __init__(self, qtt=None) -> None:
        if qtt is None:
            from optim.problems.qtt import QTTDimensionalProblem

            qtt = QTTDimensionalProblem()
        unsupported = [name for name in qtt.objective_names if name not in OBJECTIVES]
        if unsupported:
            raise ValueError(f"the numpy peer computes {', '.join(OBJECTIVES)} only, not {', '.join(unsupported)}")
        par = qtt.parameters
        self.objective_names, self.constraint_names = list(qtt.objective_names), list(qtt.constraint_names)
        self.variable_names = list(qtt.variable_names)
        self.r_P = par.r_P_mm * MM
        self.r_P_mm = par.r_P_mm
        length = (par.characteristic_length_mm or par.r_P_mm) * MM
        self.homogenise = np.array([1.0, 1.0, 1.0, length, length, length])  # J_h = J / this, by column
        self.elevation = np.deg2rad(par.elevation_deg)
        self.ratio_limits = par.leg_length_ratio
        self.kappa_limit = par.condition_number_limit
        poses = np.asarray(qtt.poses, dtype=float)  # (M, 6): x, y, z [m], α, β, γ [rad]
        self.offsets = poses[:, :3]
        self.R = rotations(poses[:, 3], poses[:, 4], poses[:, 5])  # (M, 3, 3)
        # the payload's wrench per cos φ and per sin φ (M, 6, 2), moments about the platform centre
        weight = par.payload_mass_kg * par.gravity_m_s2 * np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
        arm = self.R @ (np.array(par.centre_of_mass_mm) * MM)  # (M, 3)
        moments = np.cross(arm[:, None, :], weight[None, :, :])  # (M, 2, 3)
        self.wrench = np.concatenate([np.broadcast_to(weight, moments.shape), moments], -1).transpose(0, 2, 1)
        super().__init__(n_var=len(self.variable_names), n_obj=len(self.objective_names),
                         n_ieq_constr=len(self.constraint_names), xl=qtt.xl, xu=qtt.xu)

    def evaluate_population(self, X: NDArray) -> tuple[NDArray, NDArray]:
        """(F, G) of designs X (n, 10) in config units: F NaN where undefined (as ``Problem.evaluate``), G finite."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        n, v = len(X), dict(zip(self.variable_names, X.T, strict=True))
        r_B1, r_B2, h_B, h_PB = (v[k] * MM for k in ("r_B1_mm", "r_B2_mm", "h_B_mm", "h_PB_mm"))
        alpha = np.stack([v[f"alpha_{k}_deg"] for k in range(1, 7)], -1) * DEG  # (n, 6): α1 … α6
        nil = np.zeros(n)
        B = joints(np.stack([r_B1] * 4 + [r_B2] * 2, -1), alpha[:, [0, 0, 1, 1, 2, 2]],
                   np.stack([nil] * 4 + [h_B] * 2, -1), B_SIGNS)  # (n, 6, 3), base frame
        P = joints(np.full((n, 6), self.r_P), alpha[:, [3, 3, 4, 4, 5, 5]], np.zeros((n, 6)), P_SIGNS)
        q0 = np.stack([nil, nil, h_PB], -1)  # (n, 3): platform centre at the zero pose
        with np.errstate(invalid="ignore", divide="ignore"):
            l0 = np.linalg.norm(q0[:, None, :] + P - B, axis=-1)  # (n, 6)
            arms = P[:, None] @ np.swapaxes(self.R, -1, -2)  # R P_i, (n, M, 6, 3)
            legs = q0[:, None, None, :] + self.offsets[None, :, None, :] + arms - B[:, None]
            lengths = np.linalg.norm(legs, axis=-1)  # (n, M, 6)
            units = legs / lengths[..., None]
            J = np.concatenate([units, np.cross(arms, units)], -1)  # J = Gᵀ, one row per leg: (n, M, 6, 6)
            ratio = lengths / l0[:, None, :]
        # singular values of J_h; a J_h with a non-finite entry or σ_min ≤ 1e-12 σ_max is singular
        finite = np.all(np.isfinite(J), axis=(-2, -1))
        J = np.where(finite[..., None, None], J, np.eye(6))
        sv = np.linalg.svd(J / self.homogenise, compute_uv=False)  # (n, M, 6), descending
        singular = ~finite | (sv[..., -1] <= SINGULAR_RATIO * sv[..., 0])
        undefined = np.any(singular, axis=1)
        sv = np.where(singular[..., None], 1.0, sv)
        # G f + w = 0, G = Jᵀ; a singular pose solves with I instead (its design is reported undefined)
        G = np.where(singular[..., None, None], np.eye(6), np.swapaxes(J, -1, -2))
        forces = -np.linalg.solve(G, np.broadcast_to(self.wrench, (*G.shape[:2], 6, 2)))  # (n, M, 6 legs, 2)
        force = np.max(max_abs_over_elevation(forces[..., 0], forces[..., 1], *self.elevation), axis=(1, 2))
        objectives = {"max_leg_force_kN": force * KN, "max_condition_number": np.max(sv[..., 0] / sv[..., -1], 1)}
        F = np.column_stack([np.where(undefined, np.nan, objectives[name]) for name in self.objective_names])
        kappa_F = np.max(np.sqrt(np.sum(sv**2, -1) * np.sum(sv**-2.0, -1)) / 6.0, axis=1)
        r_min, r_max = self.ratio_limits
        with np.errstate(invalid="ignore", divide="ignore"):
            constraints = {
                "leg_length_min": np.max(1.0 - ratio / r_min, axis=(1, 2)),
                "leg_length_max": np.max(ratio / r_max - 1.0, axis=(1, 2)),
                "conditioning": np.where(undefined, np.inf, np.log10(kappa_F / self.kappa_limit)),
                "r_B1_le_r_B2": v["r_B1_mm"] / v["r_B2_mm"] - 1.0,
                "h_B_le_h_PB": v["h_B_mm"] / v["h_PB_mm"] - 1.0,
                "alpha_4_le_alpha_3": v["alpha_4_deg"] / v["alpha_3_deg"] - 1.0,
                "r_B2_le_r_P": v["r_B2_mm"] / self.r_P_mm - 1.0,
                "alpha_6_le_alpha_5": v["alpha_6_deg"] / v["alpha_5_deg"] - 1.0,
            }
        G_out = np.column_stack([constraints[name] for name in self.constraint_names]) if self.constraint_names \
            else np.zeros((n, 0))
        return F, np.where(np.isfinite(G_out), G_out, INVALID_DESIGN_VIOLATION)

    def _evaluate(self, x, out, *args, **kwargs):
        """pymoo's hook: out["F"] (n, n_obj), UNDEFINED_OBJECTIVE where undefined; out["G"] (n, n_constr)."""
        F, G = self.evaluate_population(x)
        out["F"] = np.where(np.isfinite(F), F, UNDEFINED_OBJECTIVE)
        if self.n_ieq_constr:
            out["G"] = G
